#include "imaging/debug_image.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace evar::imaging {
namespace {

cv::Point2f pt(const Vec2& p) { return {static_cast<float>(p.x()), static_cast<float>(p.y())}; }

// A colour per stent index, well spread over hue (BGR).
cv::Scalar colour(int i) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((i * 47) % 180, 220, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const auto c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

}  // namespace

void write_debug_image(const std::string& path, const Image2D& view, const DetectionContext& context,
                       const std::vector<StentObservation>& observations) {
  require(!view.empty(), "write_debug_image: empty view");
  std::vector<float> sorted = view.pixels;
  std::sort(sorted.begin(), sorted.end());
  const float lo = sorted[sorted.size() / 100], hi = sorted[sorted.size() - 1 - sorted.size() / 100];
  const float scale = hi > lo ? 255.0f / (hi - lo) : 1.0f;
  cv::Mat grey(view.height, view.width, CV_8U);
  for (int v = 0; v < view.height; ++v)
    for (int u = 0; u < view.width; ++u)
      grey.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>((view.at(u, v) - lo) * scale);
  cv::Mat img;
  cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);

  constexpr int kShift = 4;  // sub-pixel drawing: coordinates × 16
  auto fx = [](const Vec2& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * (1 << kShift))), static_cast<int>(std::lround(p.y() * (1 << kShift))));
  };
  for (const auto& path : context.paths)
    for (std::size_t i = 0; i + 1 < path.points_px.size(); ++i)
      cv::line(img, fx(path.points_px[i]), fx(path.points_px[i + 1]), cv::Scalar(0, 160, 0), 1, cv::LINE_AA, kShift);

  for (const auto& o : observations) {
    if (!o.observed) {
      // A stent not observed whose marker was found (a leg's end ring): the marker as a
      // smaller circle, and the stent's index with a "?" beside it.
      for (const Vec2& m : o.markers_px) {
        cv::circle(img, fx(m), 3 << kShift, cv::Scalar(0, 255, 255), 1, cv::LINE_AA, kShift);
        cv::putText(img, std::to_string(o.stent_index) + "?", pt(m + Vec2(5, -5)), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                    cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
      }
      continue;
    }
    const cv::Scalar c = colour(o.stent_index);
    for (const Vec2& p : o.wire_pixels_px) {
      auto& px = img.at<cv::Vec3b>(static_cast<int>(p.y()), static_cast<int>(p.x()));
      for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(0.4 * px[k] + 0.6 * c[k]);
    }
    // The fitted ring model's wire, thin and light: where it runs off the tinted wire, the
    // model (and so the barycenter taken from it) is off.
    if (o.model_wire_px.size() >= 2) {
      std::vector<cv::Point> model;
      for (const Vec2& p : o.model_wire_px) model.push_back(fx(p));
      cv::polylines(img, model, true, 0.5 * c + cv::Scalar(127, 127, 127), 1, cv::LINE_AA, kShift);
    }
    std::vector<cv::Point> hull;
    for (const Vec2& p : o.hull_px) hull.push_back(fx(p));
    cv::polylines(img, hull, true, c, 1, cv::LINE_AA, kShift);
    const Vec2 n(-o.axis_direction_px.y(), o.axis_direction_px.x());
    for (const auto& [mid, d] : {std::pair{o.proximal_center_px, o.proximal_diameter_px},
                                 std::pair{o.distal_center_px, o.distal_diameter_px}})
      cv::line(img, fx(mid - 0.5 * d * n), fx(mid + 0.5 * d * n), cv::Scalar(255, 255, 255), 1, cv::LINE_AA, kShift);
    cv::drawMarker(img, pt(o.barycenter_px), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 9, 1, cv::LINE_AA);
    for (const Vec2& m : o.markers_px)
      cv::circle(img, fx(m), 5 << kShift, cv::Scalar(0, 255, 255), 1, cv::LINE_AA, kShift);
    cv::putText(img, std::to_string(o.stent_index), pt(o.barycenter_px + Vec2(4, -4)), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw Error(cat("write_debug_image: cannot write '", path, "': ", e.what()));
  }
  require(ok, "write_debug_image: cannot write '", path, "' (expected a writable .png path)");
}

}  // namespace evar::imaging
