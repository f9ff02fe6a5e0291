#include "imaging/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace evar::imaging {
namespace {

Vec2 perp(const Vec2& a) { return Vec2(-a.y(), a.x()); }

double signed_area2(const std::vector<Vec2>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

// Extent of `points` along `dir`: [min, max] of the dot products.
std::pair<double, double> extent(const std::vector<Vec2>& points, const Vec2& origin, const Vec2& dir) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec2& p : points) {
    const double t = (p - origin).dot(dir);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return {lo, hi};
}

// Sub-pixel wire centres at both extremes of the coordinate along `dir` (relative to
// `origin`) of the pixels whose coordinate along `axis` passes `keep`: the weighted mean
// over the outermost `w` pixels of wire at each side. Returns {+inf, -inf} if none passes.
template <class Keep>
std::pair<double, double> edge_centres(const std::vector<Vec2>& pixels, const std::vector<double>& weights,
                                       const Vec2& origin, const Vec2& axis, const Vec2& dir, Keep keep, double w) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec2& p : pixels) {
    if (!keep((p - origin).dot(axis))) continue;
    const double q = (p - origin).dot(dir);
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  if (!(hi >= lo)) return {lo, hi};
  double wl = 0.0, ql = 0.0, wh = 0.0, qh = 0.0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (!keep((pixels[i] - origin).dot(axis))) continue;
    const double q = (pixels[i] - origin).dot(dir);
    const double wt = std::max(1e-6, weights[i]);
    if (q <= lo + w) { wl += wt; ql += wt * q; }
    if (q >= hi - w) { wh += wt; qh += wt * q; }
  }
  return {ql / wl, qh / wh};
}

}  // namespace

std::vector<Vec2> convex_hull(const std::vector<Vec2>& points) {
  std::vector<cv::Point2f> in;
  in.reserve(points.size());
  for (const Vec2& p : points) in.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  std::vector<cv::Point2f> hull;
  if (!in.empty()) cv::convexHull(in, hull);
  std::vector<Vec2> out;
  out.reserve(hull.size());
  for (const auto& p : hull) out.emplace_back(p.x, p.y);
  if (signed_area2(out) < 0.0) std::reverse(out.begin(), out.end());
  return out;
}

double distance_to_polyline(const Vec2& p, const std::vector<Vec2>& points, bool closed) {
  if (points.empty()) return std::numeric_limits<double>::infinity();
  double best = (points.front() - p).squaredNorm();
  const std::size_t n = points.size(), segments = closed ? n : n - 1;
  for (std::size_t k = 0; k < segments; ++k) {
    const Vec2& a = points[k];
    const Vec2 ab = points[(k + 1) % n] - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).squaredNorm());
  }
  return std::sqrt(best);
}

Vec2 polygon_centroid(const std::vector<Vec2>& poly) {
  if (poly.empty()) return Vec2::Zero();
  // Shoelace centroid, relative to the first vertex to keep the products small.
  const Vec2 o = poly.front();
  double a2 = 0.0;
  Vec2 c = Vec2::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i] - o, q = poly[(i + 1) % poly.size()] - o;
    const double cr = p.x() * q.y() - q.x() * p.y();
    a2 += cr;
    c += cr * (p + q);
  }
  if (std::abs(a2) < 1e-9) {
    Vec2 m = Vec2::Zero();
    for (const Vec2& p : poly) m += p;
    return m / static_cast<double>(poly.size());
  }
  return o + c / (3.0 * a2);
}

double end_band_length(double length, double width, double f, double sin_tilt) {
  const double ellipse = std::clamp(width * std::abs(sin_tilt), 0.0, length);  // 2 × semi-minor axis
  return ellipse + f * (length - ellipse);
}

double end_width(const std::vector<Vec2>& points, const Vec2& axis, double f, bool distal, double sin_tilt) {
  if (points.empty()) return 0.0;
  const Vec2 n = perp(axis);
  const auto [tlo, thi] = extent(points, Vec2::Zero(), axis);
  const auto [qlo, qhi] = extent(points, Vec2::Zero(), n);
  const double band = end_band_length(thi - tlo, qhi - qlo, f, sin_tilt);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec2& p : points) {
    const double t = p.dot(axis);
    if (distal ? t < thi - band : t > tlo + band) continue;
    const double q = p.dot(n);
    lo = std::min(lo, q);
    hi = std::max(hi, q);
  }
  return hi - lo;
}

void measure_stent(const std::vector<Vec2>& pixels, const std::vector<double>& weights, const Vec2& axis_prior,
                   double wire_px, double f, double sin_tilt, StentObservation& obs) {
  obs.hull_px = convex_hull(pixels);
  obs.barycenter_px = polygon_centroid(obs.hull_px);
  const Vec2 c = obs.barycenter_px;

  // Axis: the thinnest direction of the hull within ±20° of the centerline direction,
  // 0.25° steps (the hull has tens of vertices: this costs nothing).
  const double prior = std::atan2(axis_prior.y(), axis_prior.x());
  // Directions are tried by increasing deviation from the prior, so that on a plateau
  // (ties within a hundredth of a pixel) the one closest to the centerline wins.
  double best_w = std::numeric_limits<double>::infinity(), best_phi = prior;
  constexpr double kDeg = M_PI / 180.0;
  for (int k = 0; k <= 160; ++k) {
    const double dphi = 0.25 * ((k + 1) / 2) * (k % 2 ? 1.0 : -1.0);
    const double phi = prior + dphi * kDeg;
    const auto [lo, hi] = extent(obs.hull_px, c, Vec2(std::cos(phi), std::sin(phi)));
    if (hi - lo < best_w - 1e-2) {
      best_w = hi - lo;
      best_phi = phi;
    }
  }
  const Vec2 a(std::cos(best_phi), std::sin(best_phi));
  const Vec2 n = perp(a);
  obs.axis_direction_px = a;

  const double w = std::max(1.5, wire_px);
  const auto all = [](double) { return true; };
  const Vec2 b = obs.barycenter_px;
  const auto [tlo, thi] = edge_centres(pixels, weights, b, a, a, all, w);

  // Diameters in the end bands (measured from the wire-centre extents along and across the
  // axis): each band holds the whole apex ellipse of its end plus f of the zigzag height.
  const auto [wlo, whi] = edge_centres(pixels, weights, b, a, n, all, w);
  const double tl = tlo, th = thi;
  const double band = end_band_length(thi - tlo, whi - wlo, f, sin_tilt);
  // The axis found above is flat-bottomed for a tilted ring (its hull's caps are elliptic):
  // a few degrees off, a long end band's far corners would add band · sin δ to the width.
  // Each band's width is taken across the direction within ±kSpreadDeg of the normal that
  // minimises it (a band of a cylinder is thinnest across its own axis).
  constexpr double kSpreadDeg = 4.0;
  for (const bool distal : {false, true}) {
    const auto in_band = [&](double t) { return distal ? t >= th - band : t <= tl + band; };
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    Vec2 nb = n;
    for (int k = 0; k <= static_cast<int>(8 * kSpreadDeg); ++k) {  // 0.25° steps, nearest the normal first
      const double d = 0.25 * ((k + 1) / 2) * (k % 2 ? 1.0 : -1.0);
      const Vec2 nd = std::cos(d * kDeg) * n + std::sin(d * kDeg) * a;
      const auto [l, h] = edge_centres(pixels, weights, b, a, nd, in_band, w);
      if (h >= l && (!(hi >= lo) || h - l < hi - lo - 1e-9)) { lo = l; hi = h; nb = nd; }
    }
    if (!(hi >= lo)) continue;
    (distal ? obs.distal_diameter_px : obs.proximal_diameter_px) = hi - lo;
    (distal ? obs.distal_center_px : obs.proximal_center_px) =
        b + a * (distal ? th - 0.5 * band : tl + 0.5 * band) + nb * (0.5 * (lo + hi));
  }
}


std::string check_against_device(const StentObservation& obs, const ExpectedStent& expected, double px_per_mm,
                                 double sin_tilt, double wire_px, double lumen_radius_mm) {
  const double d_px = expected.diameter_mm * px_per_mm;
  // The wall holds a deployed stent: it is no wider than the lumen (oversized, it takes the
  // lumen's diameter), so the bound is the smaller of the two. Both bounds scale with it: a
  // self-expanding ring opens until the wall holds it, so in a lumen narrower than the stent
  // it is narrower too (tube seeds 3 and 4: distal rings pressed into the iliac, truth d_d
  // 0.60 and 0.57 × the unloaded diameter).
  const double held_px = lumen_radius_mm > 0.0 ? std::min(d_px, 2.0 * lumen_radius_mm * px_per_mm) : d_px;
  const double hi = 1.1 * held_px + wire_px, lo = 0.6 * held_px;
  for (const bool distal : {false, true}) {
    const double d = distal ? obs.distal_diameter_px : obs.proximal_diameter_px;
    if (d > hi || d < lo)
      return cat("its measured ", distal ? "distal" : "proximal", " diameter (", std::lround(d),
                 " px) is not that of the device's stent (", std::lround(lo), "..", std::lround(hi),
                 " px expected): the wires found are not all its own");
  }
  const double cos_tilt = std::sqrt(std::max(0.0, 1.0 - sin_tilt * sin_tilt));
  const double strut_mm = std::hypot(expected.height_mm, M_PI * expected.diameter_mm / 8.0);
  const double max_len = (strut_mm * cos_tilt + expected.diameter_mm * sin_tilt) * px_per_mm * 1.1 + 2.0 * wire_px;
  const auto [a, b] = extent(obs.hull_px, obs.barycenter_px, obs.axis_direction_px);
  if (b - a > max_len)
    return cat("its wires found span ", std::lround(b - a), " px along its axis, more than the device's stent can (",
               std::lround(max_len), " px): they include another stent's");
  return "";
}

}  // namespace evar::imaging
