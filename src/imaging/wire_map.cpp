#include "imaging/wire_map.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <span>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/log.hpp"
#include "imaging/vesselness.hpp"

namespace evar::imaging {
namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double max_stent_radius_mm(const DetectionContext& context) {
  double r = 0.0;
  for (const auto& s : context.stents) r = std::max(r, 0.5 * s.diameter_mm);
  return r;
}

// Otsu's threshold of the values in `values` (all in [0, vmax]), 256 bins.
double otsu_threshold(const std::vector<float>& values, double vmax) {
  constexpr int kBins = 256;
  std::array<double, kBins> hist{};
  for (float x : values) hist[std::min(kBins - 1, static_cast<int>(x / vmax * kBins))] += 1.0;
  const double total = static_cast<double>(values.size());
  double sum_all = 0.0;
  for (int i = 0; i < kBins; ++i) sum_all += i * hist[i];
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  int best_bin = kBins / 2;
  for (int i = 0; i < kBins; ++i) {
    w0 += hist[i];
    sum0 += i * hist[i];
    const double w1 = total - w0;
    if (w0 <= 0.0 || w1 <= 0.0) continue;
    const double m0 = sum0 / w0, m1 = (sum_all - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) { best = between; best_bin = i; }
  }
  return (best_bin + 1.0) / kBins * vmax;
}

// Draws into `mask` (offset: the image position of its (0, 0)) each projected centerline
// segment i of every path, half-width half_width_mm(path, i) at the segment's scale + 2 px
// (no segment where that is 0).
template <class HalfWidth>
void draw_band(cv::Mat& mask, const std::vector<ProjectedPath>& paths, const cv::Point& offset, HalfWidth&& half_width_mm) {
  for (const auto& path : paths)
    for (std::size_t i = 0; i + 1 < path.points_px.size(); ++i) {
      const double w_mm = half_width_mm(path, i);
      if (!(w_mm > 0.0)) continue;
      const double r = w_mm * std::max(path.px_per_mm[i], path.px_per_mm[i + 1]) + 2.0;
      const cv::Point a(cvRound(path.points_px[i].x()), cvRound(path.points_px[i].y()));
      const cv::Point b(cvRound(path.points_px[i + 1].x()), cvRound(path.points_px[i + 1].y()));
      cv::line(mask, a - offset, b - offset, cv::Scalar(1), std::max(1, cvRound(2.0 * r)), cv::LINE_8);
    }
}

}  // namespace

double typical_px_per_mm(const DetectionContext& context) {
  std::vector<double> all;
  for (const auto& p : context.paths) all.insert(all.end(), p.px_per_mm.begin(), p.px_per_mm.end());
  std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
  return all[all.size() / 2];
}

WireMap compute_wire_map(const Image2D& view, const DetectionContext& context,
                         const DetectionParams& params, double px_per_mm) {
  WireMap map;
  compute_wire_map(view, context, params, px_per_mm, map);
  return map;
}

void compute_wire_map(const Image2D& view, const DetectionContext& context, const DetectionParams& params,
                      double px_per_mm, WireMap& map) {
  const auto t0 = Clock::now();
  map.component_count = 0;
  map.roi_u0 = map.roi_v0 = map.roi_width = map.roi_height = 0;
  map.high_threshold = map.low_threshold = 0.0;
  map.width = view.width;
  map.height = view.height;
  const std::size_t n = static_cast<std::size_t>(view.width) * view.height;

  // --- mask: a band around every projected centerline line, wide enough for the largest
  // stent (band_factor leaves room for oversizing, ovalisation and centerline offset).
  // Drawn straight into the map's buffer (no full-size temporary: on this machine a page
  // fault costs more than the pixel work of most steps).
  map.band.assign(n, 0);
  cv::Mat band(view.height, view.width, CV_8U, map.band.data());
  const double radius_mm = params.band_factor * max_stent_radius_mm(context);
  draw_band(band, context.paths, cv::Point(0, 0), [&](const ProjectedPath&, std::size_t) { return radius_mm; });
  const cv::Rect roi = cv::boundingRect(band);
  map.normalized.assign(n, 1.0f);
  map.vesselness.assign(n, 0.0f);
  map.wire.assign(n, 0);
  map.component.assign(n, 0);
  map.orientation.assign(n, 0.0f);
  map.faint.assign(n, 0);
  if (roi.area() == 0) return;  // no centerline inside the image: nothing to find
  map.roi_u0 = roi.x;
  map.roi_v0 = roi.y;
  map.roi_width = roi.width;
  map.roi_height = roi.height;
  const auto t_band = Clock::now();

  // --- background normalisation: a grey closing (max filter) wider than wires and
  // markers removes them, a blur smooths the result; view / background puts the
  // background at 1 whatever the dose and the anatomy behind the stent.
  const cv::Mat full(view.height, view.width, CV_32F, const_cast<float*>(view.pixels.data()));
  const cv::Mat image = full(roi);
  const double wire_px = context.wire_diameter_mm * px_per_mm;
  const double marker_px = context.marker_diameter_mm * px_per_mm;
  const int k = 2 * static_cast<int>(std::ceil(std::max(3.0 * wire_px, 1.5 * marker_px))) + 1;
  cv::Mat background;
  cv::dilate(image, background, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  cv::GaussianBlur(background, background, cv::Size(), 0.5 * k);
  cv::max(background, 1e-6, background);
  cv::Mat normalized;
  cv::divide(image, background, normalized);  // a new, continuous ROI-sized buffer
  const auto t_background = Clock::now();

  // --- Frangi vesselness; sigmas bracket the wire's apparent half-width. For a bar of
  // width w the scale-normalised line response peaks near sigma = w/(2·sqrt(3)) ≈ 0.3 w and
  // blurred (focal spot, detector) wires sit higher, hence 0.35 w .. 0.7 w, never below
  // 0.6 px where the discrete Hessian stops being a second derivative.
  const double pitch = view.spacing_mm.x();
  VesselnessParams vp;
  vp.sigma_min_mm = std::max(0.6, 0.35 * wire_px) * pitch;
  vp.sigma_max_mm = std::max(1.2, 0.7 * wire_px) * pitch;
  vp.sigma_steps = params.frangi_scales;
  vp.beta = params.frangi_beta;
  vp.gamma = params.frangi_gamma;
  const std::vector<float> vroi =
      frangi_vesselness(std::span<const float>(normalized.ptr<float>(), static_cast<std::size_t>(roi.area())), roi.width,
                        roi.height, view.spacing_mm.x(), view.spacing_mm.y(), vp);
  const auto t_frangi = Clock::now();

  std::vector<float> in_band;
  in_band.reserve(static_cast<std::size_t>(roi.area()));
  float vmax = 0.0f;
  for (int v = 0; v < roi.height; ++v) {
    const std::size_t row = static_cast<std::size_t>(roi.x) + static_cast<std::size_t>(v + roi.y) * view.width;
    std::copy_n(normalized.ptr<float>(v), roi.width, map.normalized.data() + row);
    for (int u = 0; u < roi.width; ++u) {
      if (!map.band[row + u]) continue;
      const float x = vroi[static_cast<std::size_t>(u) + static_cast<std::size_t>(v) * roi.width];
      map.vesselness[row + u] = x;
      vmax = std::max(vmax, x);
    }
  }
  if (vmax <= 0.0f) return;
  // Otsu between "wire" and "not wire" among responding pixels: the zero mass (wrong sign
  // of curvature) would otherwise dominate the histogram.
  const float floor = 0.02f * vmax;
  for (int v = 0; v < roi.height; ++v) {
    const float* row = map.vesselness.data() + static_cast<std::size_t>(roi.x) + static_cast<std::size_t>(v + roi.y) * view.width;
    for (int u = 0; u < roi.width; ++u)
      if (row[u] > floor) in_band.push_back(row[u]);  // 0 outside the band
  }
  if (in_band.size() < 16) return;
  map.high_threshold = otsu_threshold(in_band, vmax);
  map.low_threshold = params.hysteresis_low_ratio * map.high_threshold;
  // The faint wire: at least the low threshold, in the band or, where the lumen is wider than
  // the band, within the lumen's wall (+ a wire), over the band's box (where the vesselness is).
  cv::Mat reach(roi.height, roi.width, CV_8U, cv::Scalar(0));
  draw_band(reach, context.paths, roi.tl(), [&](const ProjectedPath& path, std::size_t i) {
    if (path.radius_mm.size() != path.points_px.size()) return 0.0;
    const double lumen_mm = std::max(path.radius_mm[i], path.radius_mm[i + 1]) + context.wire_diameter_mm;
    return lumen_mm > radius_mm ? lumen_mm : 0.0;
  });
  for (int v = 0; v < roi.height; ++v) {
    const std::size_t row = static_cast<std::size_t>(roi.x) + static_cast<std::size_t>(v + roi.y) * view.width;
    for (int u = 0; u < roi.width; ++u) {
      const std::size_t g = row + static_cast<std::size_t>(u);
      map.faint[g] = (map.band[g] || reach.at<std::uint8_t>(v, u)) &&
                     vroi[static_cast<std::size_t>(u) + static_cast<std::size_t>(v) * roi.width] >= map.low_threshold;
    }
  }

  // --- hysteresis, on the ROI: keep low-threshold components that contain a
  // high-threshold pixel and are long enough to be wire (area ≥ length · apparent width).
  auto global = [&](int u, int v) { return static_cast<std::size_t>(u + roi.x) + static_cast<std::size_t>(v + roi.y) * view.width; };
  cv::Mat low(roi.height, roi.width, CV_8U, cv::Scalar(0));
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) low.at<std::uint8_t>(v, u) = map.vesselness[global(u, v)] >= map.low_threshold;
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(low, labels, stats, centroids, 8, CV_32S);
  std::vector<char> has_high(static_cast<std::size_t>(count), 0);
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const int c = labels.at<int>(v, u);
      if (c > 0 && map.vesselness[global(u, v)] >= map.high_threshold) has_high[static_cast<std::size_t>(c)] = 1;
    }
  const double min_area = params.min_component_mm * px_per_mm * std::max(1.0, wire_px);
  std::vector<int> relabel(static_cast<std::size_t>(count), 0);
  for (int c = 1; c < count; ++c)
    if (has_high[static_cast<std::size_t>(c)] && stats.at<int>(c, cv::CC_STAT_AREA) >= min_area)
      relabel[static_cast<std::size_t>(c)] = ++map.component_count;
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const int c = relabel[static_cast<std::size_t>(labels.at<int>(v, u))];
      if (c > 0) {
        map.wire[global(u, v)] = 1;
        map.component[global(u, v)] = c;
      }
    }
  const auto t_hysteresis = Clock::now();

  // --- wire direction: the Hessian eigenvector of the smaller-magnitude eigenvalue (along
  // the line), at the wire's own scale; lets the separation follow a wire through a
  // crossing with another one.
  const double sigma_px = std::max(1.0, 0.5 * wire_px);
  cv::Mat g, dxx, dyy, dxy;
  cv::GaussianBlur(normalized, g, cv::Size(), sigma_px);
  cv::Sobel(g, dxx, CV_32F, 2, 0, 3);
  cv::Sobel(g, dyy, CV_32F, 0, 2, 3);
  cv::Sobel(g, dxy, CV_32F, 1, 1, 3);
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const std::size_t gi = static_cast<std::size_t>(u + roi.x) + static_cast<std::size_t>(v + roi.y) * view.width;
      if (!map.wire[gi]) continue;
      // Angle of the eigenvector of the largest eigenvalue (across a dark line) is
      // ½·atan2(2 hxy, hxx − hyy); the line runs perpendicular to it.
      const double across = 0.5 * std::atan2(2.0 * dxy.at<float>(v, u), dxx.at<float>(v, u) - dyy.at<float>(v, u));
      double along = across + 0.5 * M_PI;
      along = std::fmod(along + 2.0 * M_PI, M_PI);
      map.orientation[gi] = static_cast<float>(along);
    }
  log::debug("compute_wire_map: ROI ", roi.width, " x ", roi.height, " px; band ", ms(t0, t_band), " ms, background ",
             ms(t_band, t_background), " ms, Frangi ", ms(t_background, t_frangi), " ms, thresholds and hysteresis ",
             ms(t_frangi, t_hysteresis), " ms, orientation ", ms(t_hysteresis, Clock::now()), " ms");
}

}  // namespace evar::imaging
