#include "imaging/line_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace evar::imaging {

namespace {

// Unit direction of the projected centerline line nearest to `p` (any line, at its nearest
// segment), or zero if there is none.
Vec2 nearest_path_direction(const std::vector<ProjectedPath>& paths, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  Vec2 dir = Vec2::Zero();
  for (const ProjectedPath& path : paths)
    for (std::size_t i = 0; i + 1 < path.points_px.size(); ++i) {
      const Vec2 a = path.points_px[i], d = path.points_px[i + 1] - a;
      const double len2 = d.squaredNorm();
      if (len2 <= 0.0) continue;
      const double t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
      const double e = (p - a - t * d).squaredNorm();
      if (e < best) { best = e; dir = d / std::sqrt(len2); }
    }
  return dir;
}

}  // namespace

int remove_long_lines(WireMap& map, const std::vector<ProjectedPath>& paths, const LineLimits& limits) {
  const int w = map.roi_width, h = map.roi_height;
  const double min_length_px = std::min(limits.any_direction_px, limits.across_axis_px);
  if (w <= 0 || h <= 0 || min_length_px <= 0.0) return 0;
  cv::Mat roi(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      roi.at<std::uint8_t>(y, x) = map.wire[static_cast<std::size_t>(x + map.roi_u0 + map.width * (y + map.roi_v0))] ? 255 : 0;
  // Probabilistic Hough: 1 px × 0.5° cells; a line needs votes from half its length and
  // may bridge gaps of 8 px (where a wire crossing it or a marker suppresses the line's
  // vesselness).
  std::vector<cv::Vec4i> lines;
  const int votes = std::max(10, static_cast<int>(0.5 * min_length_px));
  cv::HoughLinesP(roi, lines, 1.0, CV_PI / 360.0, votes, min_length_px, 8.0);
  int erased = 0;
  for (const cv::Vec4i& l : lines) {
    const Vec2 a(l[0], l[1]), b(l[2], l[3]);
    const Vec2 d = (b - a).normalized();
    // Runs across the stent axis (within 20° of its normal) go from a shorter length, and
    // farther past their ends: an end plate's edge crosses the whole band, and the bits of
    // it the Hough segment misses beside a stent's side wire would widen that stent's hull.
    const Vec2 axis = nearest_path_direction(paths, 0.5 * (a + b) + Vec2(map.roi_u0, map.roi_v0));
    const bool across = std::abs(axis.dot(d)) <= std::sin(M_PI / 9.0);
    if (!across && (b - a).norm() < limits.any_direction_px) continue;
    const double past = across ? limits.across_axis_px : 4.0;
    double dir = std::atan2(d.y(), d.x());
    if (dir < 0.0) dir += M_PI;
    const int x0 = std::max(0, std::min(l[0], l[2]) - static_cast<int>(past) - 2), x1 = std::min(w - 1, std::max(l[0], l[2]) + static_cast<int>(past) + 2);
    const int y0 = std::max(0, std::min(l[1], l[3]) - static_cast<int>(past) - 2), y1 = std::min(h - 1, std::max(l[1], l[3]) + static_cast<int>(past) + 2);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t g = static_cast<std::size_t>(x + map.roi_u0 + map.width * (y + map.roi_v0));
        if (!map.wire[g]) continue;
        const Vec2 p(x, y);
        const double t = std::clamp((p - a).dot(d), -past, (b - a).norm() + past);
        if ((p - a - t * d).norm() > 2.0) continue;
        double turn = std::abs(map.orientation[g] - dir);
        turn = std::min(turn, M_PI - turn);
        if (turn > M_PI / 9.0) continue;
        map.wire[g] = 0;
        map.component[g] = 0;
        ++erased;
      }
  }
  if (erased == 0) return 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      roi.at<std::uint8_t>(y, x) = map.wire[static_cast<std::size_t>(x + map.roi_u0 + map.width * (y + map.roi_v0))] ? 255 : 0;
  // Relabel; the line's leftover fragments smaller than the wire map's minimum component go.
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(roi, labels, stats, centroids, 8, CV_32S);
  std::vector<int> relabel(static_cast<std::size_t>(count), 0);
  map.component_count = 0;
  for (int c = 1; c < count; ++c)
    if (stats.at<int>(c, cv::CC_STAT_AREA) >= limits.min_area_px) relabel[static_cast<std::size_t>(c)] = ++map.component_count;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t g = static_cast<std::size_t>(x + map.roi_u0 + map.width * (y + map.roi_v0));
      const int c = relabel[static_cast<std::size_t>(labels.at<int>(y, x))];
      map.component[g] = c;
      if (c == 0 && map.wire[g]) {
        map.wire[g] = 0;
        ++erased;
      }
    }
  return erased;
}

}  // namespace evar::imaging
