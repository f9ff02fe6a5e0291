#include "imaging/separation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "imaging/parallel.hpp"

namespace evar::imaging {
namespace {

constexpr double kBinMm = 0.25;  // profile resolution along the centerline, mm
constexpr float kFar = std::numeric_limits<float>::infinity();
// A stent in a lumen more than 10 % wider than itself is not held coaxial by the wall; it
// may tilt on its own by up to ~20° (phantom: free rings in the sac at up to 15°).
constexpr double kFreeLumenRatio = 1.1;
constexpr double kTanFreeTilt = 0.364;  // tan 20°

// Arc lengths and distance of each pixel of `pixels` with respect to `path`.
// A distance transform with labels finds the nearest rasterised centerline point in
// O(pixels); the exact foot point is then refined on the neighbouring segments.
//
// Where the centerline is tilted out of the image plane by α, a point of the stent
// cylinder (radius R, clock angle θ, axial position z) projects q = R·|cos θ| across the
// projected centerline and ±R·|sin θ|·sin α along it: its foot point's arc length is
// z ± R·|sin θ|·tan α. The two candidates s∓ = s_foot ∓ R·sqrt(1 − (q/R)²)·tan α are the
// arc lengths of the cylinder's front and back points seen at that pixel; for an
// in-plane centerline they coincide with the foot point.
void parameterise(const WireMap& map, const ProjectedPath& path, const std::vector<int>& pixels,
                  double default_radius_mm, std::vector<float>& s_lo, std::vector<float>& s_hi,
                  std::vector<float>& dist_px, std::vector<float>* lateral_px = nullptr) {
  if (lateral_px) lateral_px->assign(pixels.size(), 0.0f);
  s_lo.assign(pixels.size(), 0.0f);
  s_hi.assign(pixels.size(), 0.0f);
  dist_px.assign(pixels.size(), kFar);
  const int w = map.roi_width, h = map.roi_height;
  cv::Mat sites(h, w, CV_8U, cv::Scalar(255));
  cv::Mat segment(h, w, CV_32S, cv::Scalar(-1));
  const auto& pts = path.points_px;
  bool any = false;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[i + 1];
    const int steps = static_cast<int>(std::ceil((b - a).norm() / 0.5)) + 1;
    for (int k = 0; k <= steps; ++k) {
      const Vec2 p = a + (b - a) * (static_cast<double>(k) / steps);
      const int x = static_cast<int>(std::lround(p.x())) - map.roi_u0;
      const int y = static_cast<int>(std::lround(p.y())) - map.roi_v0;
      if (x < 0 || y < 0 || x >= w || y >= h) continue;
      sites.at<std::uint8_t>(y, x) = 0;
      segment.at<int>(y, x) = static_cast<int>(i);
      any = true;
    }
  }
  if (!any) return;
  cv::Mat dist, labels;
  cv::distanceTransform(sites, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  double max_label = 0.0;
  cv::minMaxLoc(labels, nullptr, &max_label);
  std::vector<int> label_segment(static_cast<std::size_t>(max_label) + 1, -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (sites.at<std::uint8_t>(y, x) == 0)
        label_segment[static_cast<std::size_t>(labels.at<int>(y, x))] = segment.at<int>(y, x);

  const int last = static_cast<int>(pts.size()) - 2;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const int u = pixels[k] % map.width, v = pixels[k] / map.width;
    const int seg = label_segment[static_cast<std::size_t>(labels.at<int>(v - map.roi_v0, u - map.roi_u0))];
    if (seg < 0) continue;
    const Vec2 p(u, v);
    double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
    int best_i = seg;
    double best_t = 0.0;
    for (int i = std::max(0, seg - 2); i <= std::min(last, seg + 2); ++i) {
      const Vec2 a = pts[i], d = pts[i + 1] - pts[i];
      const double len2 = d.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
      const double e = (p - a - t * d).norm();
      if (e < best) {
        best = e;
        best_s = path.arc_mm[i] + t * (path.arc_mm[i + 1] - path.arc_mm[i]);
        best_i = i;
        best_t = t;
      }
    }
    // Tilt of the segment: its projected length is ppm · cos α per mm of 3D arc length.
    const std::size_t i = static_cast<std::size_t>(best_i);
    const double ds = path.arc_mm[i + 1] - path.arc_mm[i];
    const double ppm = path.px_per_mm[i] + best_t * (path.px_per_mm[i + 1] - path.px_per_mm[i]);
    const double cos_a = ds > 0.0 ? std::clamp((pts[i + 1] - pts[i]).norm() / (ppm * ds), 0.05, 1.0) : 1.0;
    const double tan_a = std::sqrt(1.0 - cos_a * cos_a) / cos_a;
    const double lumen = path.radius_mm.empty()
                             ? default_radius_mm
                             : path.radius_mm[i] + best_t * (path.radius_mm[i + 1] - path.radius_mm[i]);
    const double radius = std::min(default_radius_mm, lumen);
    // Where the lumen is wider than the stents (a sac), a ring is not held coaxial with the
    // centerline and may tilt on its own, out of the image plane too: its front and back
    // may then be kFreeTiltDeg apart in arc length whatever the line's own tilt.
    const double tan_use = lumen > kFreeLumenRatio * default_radius_mm ? std::max(tan_a, kTanFreeTilt) : tan_a;
    const double c = std::min(1.0, best / (radius * ppm));
    const double half = radius * std::sqrt(1.0 - c * c) * tan_use;
    if (lateral_px) {
      const Vec2 d = pts[i + 1] - pts[i];
      const Vec2 r = p - pts[i];
      (*lateral_px)[k] = static_cast<float>(d.x() * r.y() - d.y() * r.x() >= 0.0 ? best : -best);
    }
    s_lo[k] = static_cast<float>(best_s - half);
    s_hi[k] = static_cast<float>(best_s + half);
    dist_px[k] = static_cast<float>(best);
  }
}

// Wire-pixel count per bin of arc length along one path, with prefix sums.
struct Profile {
  double s0 = 0.0;
  std::vector<double> counts;
  std::vector<double> prefix;  // prefix[i] = sum counts[0..i)

  int bin(double s) const { return static_cast<int>(std::floor((s - s0) / kBinMm)); }
  double mass(double lo, double hi) const {
    if (hi <= lo) return 0.0;
    const int n = static_cast<int>(counts.size());
    const int a = std::clamp(bin(lo), 0, n), b = std::clamp(bin(hi), 0, n);
    return prefix[static_cast<std::size_t>(b)] - prefix[static_cast<std::size_t>(a)];
  }
  double at(double s) const {
    const int b = bin(s);
    return (b < 0 || b >= static_cast<int>(counts.size())) ? 0.0 : counts[static_cast<std::size_t>(b)];
  }
};

// The profile smoothed with a Gaussian of σ = 0.5 mm (two bins), for minima between rings.
Profile smoothed(const Profile& prof) {
  Profile out = prof;
  const int r = 4;
  const double sigma_bins = 0.5 / kBinMm;
  for (std::size_t i = 0; i < prof.counts.size(); ++i) {
    double acc = 0.0, wsum = 0.0;
    for (int k = -r; k <= r; ++k) {
      const long j = static_cast<long>(i) + k;
      if (j < 0 || j >= static_cast<long>(prof.counts.size())) continue;
      const double w = std::exp(-0.5 * k * k / (sigma_bins * sigma_bins));
      acc += w * prof.counts[static_cast<std::size_t>(j)];
      wsum += w;
    }
    out.counts[i] = acc / wsum;
  }
  return out;
}

// The device does not follow the lumen centerline: it takes a straighter route through the
// sac, and the legs sit beside each other. Each projected line is moved, point by point,
// across itself onto the middle of the wire seen around it — the
// the middle of the lateral extent of the wire pixels within ±kRecentreWindowMm of arc
// length (a ring's projection is symmetric about its axis) — smoothed along the line, capped by the lumen radius, kept where no wire is
// (nearest offset). The 3D arc lengths and scales stay: the offset is across the line.
constexpr double kRecentreWindowMm = 8.0;

// `use[k]`: pixel k is near this line and no other line is clearly nearer (below a fork,
// the other leg's wire must not pull the line towards it).
// `lo`, `hi`, `lat`: the wire pixels' candidate arc lengths and signed offsets on this line
// (parameterise); `radius_mm` caps the move where the line has no lumen radii.
void recentre_path(ProjectedPath& path, const std::vector<float>& lo, const std::vector<float>& hi,
                   const std::vector<float>& lat, const std::vector<char>& use, double radius_mm,
                   bool route_arc) {
  std::vector<std::pair<float, float>> by_s;  // (foot arc length, signed offset px)
  for (std::size_t k = 0; k < use.size(); ++k)
    if (use[k]) by_s.emplace_back(0.5f * (lo[k] + hi[k]), lat[k]);
  std::sort(by_s.begin(), by_s.end());
  const std::size_t n = path.points_px.size();
  std::vector<double> offset(n, std::numeric_limits<double>::quiet_NaN());
  // Windows holding less than half the median wire of the non-empty ones see a ring's end
  // or stray pixels only, whose lateral extent is not the ring's: they take a neighbour's.
  std::vector<std::pair<std::ptrdiff_t, std::ptrdiff_t>> ranges(n);
  std::vector<std::ptrdiff_t> counts;
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = std::lower_bound(by_s.begin(), by_s.end(), std::pair{static_cast<float>(path.arc_mm[i] - kRecentreWindowMm), -kFar});
    const auto b = std::upper_bound(by_s.begin(), by_s.end(), std::pair{static_cast<float>(path.arc_mm[i] + kRecentreWindowMm), kFar});
    ranges[i] = {a - by_s.begin(), b - by_s.begin()};
    if (b > a) counts.push_back(b - a);
  }
  if (counts.empty()) return;
  std::nth_element(counts.begin(), counts.begin() + counts.size() / 2, counts.end());
  const double min_count = std::max(20.0, 0.5 * static_cast<double>(counts[counts.size() / 2]));
  std::vector<float> window;
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = by_s.begin() + ranges[i].first, b = by_s.begin() + ranges[i].second;
    if (b - a < min_count) continue;
    window.clear();
    for (auto it = a; it != b; ++it) window.push_back(it->second);
    // Middle of the lateral extent (5th and 95th percentiles: a ring's side wires are its
    // densest part, its lateral profile bimodal, so a median would fall in the sparse middle).
    const std::size_t k05 = window.size() / 20, k95 = window.size() - 1 - window.size() / 20;
    std::nth_element(window.begin(), window.begin() + k05, window.end());
    const float q05 = window[k05];
    std::nth_element(window.begin(), window.begin() + k95, window.end());
    const float q95 = window[k95];
    const double cap = (path.radius_mm.empty() ? radius_mm : path.radius_mm[i]) * path.px_per_mm[i];
    offset[i] = std::clamp(0.5 * (q05 + q95), -cap, cap);
  }
  // Fill the gaps with the nearest offset, then smooth (σ = window / 2 in arc length).
  int last = -1;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isnan(offset[i])) last = static_cast<int>(i);
    else if (last >= 0) offset[i] = offset[static_cast<std::size_t>(last)];
  if (last < 0) return;
  for (std::size_t i = n; i-- > 0;)
    if (!std::isnan(offset[i])) last = static_cast<int>(i);
    else offset[i] = offset[static_cast<std::size_t>(last)];
  std::vector<Vec2> moved(n);
  std::vector<double> route_ds(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double acc = 0.0, wsum = 0.0;
    const double sigma = 0.5 * kRecentreWindowMm;
    for (std::size_t j = 0; j < n; ++j) {
      const double ds = path.arc_mm[j] - path.arc_mm[i];
      if (std::abs(ds) > 3.0 * sigma) continue;
      const double w = std::exp(-0.5 * ds * ds / (sigma * sigma));
      acc += w * offset[j];
      wsum += w;
    }
    const Vec2 d = path.points_px[std::min(i + 1, n - 1)] - path.points_px[i == 0 ? 0 : i - 1];
    const Vec2 normal = d.norm() > 0.0 ? Vec2(Vec2(-d.y(), d.x()) / d.norm()) : Vec2(Vec2::Zero());
    // The sign convention of parameterise: positive offsets on the side of d × r > 0,
    // i.e. along (−d_y, d_x).
    moved[i] = path.points_px[i] + (acc / wsum) * normal;
  }
  // The moved line is the device's route: its arc length is the route's, not the lumen's
  // (across a sac the device is shorter than the lumen's wiggling centerline, and the fit's
  // spacing is the device's). Each segment keeps the lumen's depth change (the view cannot
  // see the route's) and takes the moved line's in-plane length.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double ds = path.arc_mm[i + 1] - path.arc_mm[i];
    const double k = 0.5 * (path.px_per_mm[i] + path.px_per_mm[i + 1]);
    const double in_plane = (path.points_px[i + 1] - path.points_px[i]).norm() / k;
    const double depth2 = std::max(0.0, ds * ds - in_plane * in_plane);
    const double moved_len = (moved[i + 1] - moved[i]).norm() / k;
    route_ds[i] = std::sqrt(moved_len * moved_len + depth2);
  }
  if (route_arc)
    for (std::size_t i = 0; i + 1 < n; ++i) path.arc_mm[i + 1] = path.arc_mm[i] + std::max(1e-6, route_ds[i]);
  path.points_px = std::move(moved);
}

struct Chain {
  std::vector<int> stents;  // device indices, proximal -> distal
  int path = -1;
  double score = 0.0;
  bool ambiguous = false;
  double second_score = 0.0;
  std::vector<char> stent_ambiguous;  // per stent (refit_parts may clear the main body's or a leg's)
  std::vector<double> center_mm, boundary_mm, boundary_density;  // boundary i: between i, i+1
  double low_mm = 0.0, high_mm = 0.0;
  bool spanned = false;  // placed by span_fit (a single-branch device's touching rings)
};

// A fitted chain: the score, the barycenter arc length of each stent, and the best score
// of any alignment whose first stent is at least half a stent spacing away (runner-up).
struct FitResult {
  double score = -std::numeric_limits<double>::infinity();
  std::vector<double> centers_mm;
  double second = -std::numeric_limits<double>::infinity();
};

// Splits between consecutive stents of a fitted chain: the minimum of the smoothed wire
// profile between the two fitted centres, within 0.35 of a height of the fitted gap
// (ties go to the gap's middle).
std::vector<double> locate_boundaries(const Chain& c, const DetectionContext& ctx, const Profile& smooth) {
  auto height = [&](std::size_t i) { return ctx.stents[static_cast<std::size_t>(c.stents[i])].height_mm; };
  std::vector<double> out;
  for (std::size_t i = 0; i + 1 < c.stents.size(); ++i) {
    const double end_a = c.center_mm[i] + 0.5 * height(i);
    const double start_b = c.center_mm[i + 1] - 0.5 * height(i + 1);
    const double gap_mid = 0.5 * (end_a + start_b);
    const double lo = std::max(c.center_mm[i], end_a - 0.35 * height(i));
    const double hi = std::min(c.center_mm[i + 1], start_b + 0.35 * height(i + 1));
    double best_s = gap_mid, best_v = std::numeric_limits<double>::infinity();
    for (double x = lo; x <= hi; x += kBinMm) {
      const double v = smooth.at(x) + 1e-6 * std::abs(x - gap_mid);
      if (v < best_v) { best_v = v; best_s = x; }
    }
    out.push_back(best_s);
  }
  return out;
}

double fitted_center(const Chain& c, const DetectionContext& ctx, std::size_t i, double shift, double scale) {
  const double x0 = ctx.stents[static_cast<std::size_t>(c.stents.front())].position_mm;
  return shift + scale * (ctx.stents[static_cast<std::size_t>(c.stents[i])].position_mm - x0);
}

// Template score: wire inside the stents' boxes minus wire in the gaps between them,
// minus `empty_cost` per box for the part of it that lies on the visible centerline (so
// that a box put where the image shows the centerline but no wire costs, while a stent
// beyond the image costs nothing).
double template_score(const Chain& c, const DetectionContext& ctx, const Profile& prof, double shift, double scale,
                      double empty_cost, double vis_lo, double vis_hi) {
  double score = 0.0, prev_end = 0.0;
  for (std::size_t i = 0; i < c.stents.size(); ++i) {
    const double h = ctx.stents[static_cast<std::size_t>(c.stents[i])].height_mm;
    const double mid = fitted_center(c, ctx, i, shift, scale);
    score += prof.mass(mid - 0.5 * h, mid + 0.5 * h);
    if (empty_cost > 0.0)
      score -= empty_cost * std::max(0.0, std::min(vis_hi, mid + 0.5 * h) - std::max(vis_lo, mid - 0.5 * h)) / h;
    if (i > 0) score -= prof.mass(prev_end, mid - 0.5 * h);
    prev_end = mid + 0.5 * h;
  }
  return score;
}

// Exhaustive search of shift (bin steps) × axial scale (1 % steps) of the chain's template;
// its runner-up decides whether the device's position is ambiguous.
FitResult rigid_search(const Chain& c, const DetectionContext& ctx, const Profile& prof, const ProjectedPath& path,
                       const DetectionParams& params, double empty_cost, double vis_lo, double vis_hi) {
  const auto& first = ctx.stents[static_cast<std::size_t>(c.stents.front())];
  const auto& last = ctx.stents[static_cast<std::size_t>(c.stents.back())];
  const double span = last.position_mm - first.position_mm;
  double min_spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < c.stents.size(); ++i)
    min_spacing = std::min(min_spacing, ctx.stents[static_cast<std::size_t>(c.stents[i])].position_mm -
                                            ctx.stents[static_cast<std::size_t>(c.stents[i - 1])].position_mm);
  if (!std::isfinite(min_spacing)) min_spacing = first.height_mm;
  const double lo = path.arc_mm.front() - span * (1.0 + params.fit_scale_range) - first.height_mm;
  const double hi = path.arc_mm.back() + first.height_mm;
  FitResult best;
  double best_shift = lo, best_scale = 1.0;
  std::vector<std::pair<double, double>> by_shift;  // (shift, best score over scales)
  for (double shift = lo; shift <= hi; shift += kBinMm) {
    double top = -std::numeric_limits<double>::infinity();
    for (double k = 1.0 - params.fit_scale_range; k <= 1.0 + params.fit_scale_range + 1e-9; k += 0.01) {
      const double s = template_score(c, ctx, prof, shift, k, empty_cost, vis_lo, vis_hi);
      top = std::max(top, s);
      if (s > best.score) { best.score = s; best_shift = shift; best_scale = k; }
    }
    by_shift.emplace_back(shift, top);
  }
  // Runner-up: the best alignment at least half a stent spacing away from the winner.
  for (const auto& [shift, s] : by_shift)
    if (std::abs(shift - best_shift) >= 0.5 * min_spacing) best.second = std::max(best.second, s);
  for (std::size_t i = 0; i < c.stents.size(); ++i) best.centers_mm.push_back(fitted_center(c, ctx, i, best_shift, best_scale));
  return best;
}

// Two passes: the plain template finds the rings; half their median wire mass is then the
// cost of a box left empty on the visible centerline, which removes the ambiguity of a
// device with more (identical) stents than the image shows.
FitResult fit_chain(const Chain& c, const DetectionContext& ctx, const Profile& prof, const ProjectedPath& path,
                    const DetectionParams& params, double vis_lo, double vis_hi) {
  const FitResult plain = rigid_search(c, ctx, prof, path, params, 0.0, vis_lo, vis_hi);
  std::vector<double> masses;
  for (std::size_t i = 0; i < plain.centers_mm.size(); ++i) {
    const double h = ctx.stents[static_cast<std::size_t>(c.stents[i])].height_mm;
    const double m = prof.mass(plain.centers_mm[i] - 0.5 * h, plain.centers_mm[i] + 0.5 * h);
    if (m > 0.0) masses.push_back(m);
  }
  if (masses.empty()) return plain;
  std::nth_element(masses.begin(), masses.begin() + masses.size() / 2, masses.end());
  return rigid_search(c, ctx, prof, path, params, 0.5 * masses[masses.size() / 2], vis_lo, vis_hi);
}

// Deployed rings of a single-branch device touch in projection (compressed, they grow
// taller; the fabric keeps their spacing the device's to ~0.2 mm): there are no gaps for the
// template to find, and its gap term then pulls the gaps onto whatever density minima the
// rings' own struts make (tube seed 1: 3 mm off). What is seen without ambiguity is where the
// device's wire begins and ends along its route. The device's extent — from half a spacing
// before the first ring's centre to half a spacing past the last one's, scale 1 — is slid
// along the profile; the score (wire inside − wire outside, visible part) is flat while the
// extent holds all the wire, and the centre of that plateau (or the peak, if the rings reach
// past it) puts the rings. Empty when the plateau is wider than half a spacing or an end is
// outside the visible line (nothing then pins the device).
std::vector<double> span_fit(const Chain& c, const DetectionContext& ctx, const Profile& prof, double vis_lo,
                             double vis_hi) {
  auto pos = [&](std::size_t i) { return ctx.stents[static_cast<std::size_t>(c.stents[i])].position_mm; };
  const std::size_t n = c.stents.size();
  if (n < 2) return {};
  const double first_gap = pos(1) - pos(0), last_gap = pos(n - 1) - pos(n - 2);
  const double ext_lo = -0.5 * first_gap, ext_hi = pos(n - 1) - pos(0) + 0.5 * last_gap;
  const double total = prof.mass(vis_lo, vis_hi);
  if (!(total > 0.0)) return {};
  std::vector<std::pair<double, double>> scores;  // (first centre, score)
  double best = -std::numeric_limits<double>::infinity();
  for (double c0 = vis_lo - ext_lo; c0 + ext_hi <= vis_hi; c0 += kBinMm) {
    const double score = 2.0 * prof.mass(c0 + ext_lo, c0 + ext_hi) - total;
    scores.emplace_back(c0, score);
    best = std::max(best, score);
  }
  if (scores.empty()) return {};
  // Plateau: within 0.5 % of the wire of the best (a few noise pixels per bin).
  const double tol = 0.005 * total;
  std::size_t at = 0;
  while (scores[at].second < best) ++at;
  std::size_t a = at, b = at;
  while (a > 0 && scores[a - 1].second >= best - tol) --a;
  while (b + 1 < scores.size() && scores[b + 1].second >= best - tol) ++b;
  if (a == 0 || b + 1 == scores.size()) return {};  // an end at the visible line's end
  if (scores[b].first - scores[a].first > 0.5 * std::min(first_gap, last_gap)) return {};
  const double c0 = 0.5 * (scores[a].first + scores[b].first);
  std::vector<double> centers;
  for (std::size_t i = 0; i < n; ++i) centers.push_back(c0 + pos(i) - pos(0));
  return centers;
}

// The whole chain (main body + leg) fits ambiguously, e.g. when the deployed spacing of the
// legs is not the device's: the main body alone is fitted, and if that is unambiguous, the
// leg alone on the profile beyond the main body's fitted end (its wire removed from the
// profile, so the leg cannot be put on the main body's rings). Each part that fits
// unambiguously keeps its own centres.
void refit_parts(Chain& c, const DetectionContext& ctx, const Profile& prof, const DetectionParams& params,
                 double vis_lo, double vis_hi) {
  const ProjectedPath& path = ctx.paths[static_cast<std::size_t>(c.path)];
  Chain main_part, leg;
  std::vector<std::size_t> main_at, leg_at;
  for (std::size_t i = 0; i < c.stents.size(); ++i) {
    const bool on_main = ctx.stents[static_cast<std::size_t>(c.stents[i])].branch == 0;
    (on_main ? main_part : leg).stents.push_back(c.stents[i]);
    (on_main ? main_at : leg_at).push_back(i);
  }
  if (main_part.stents.size() < 2 || leg.stents.empty()) return;
  auto unambiguous = [](const FitResult& f, std::size_t n) {
    return f.score > 0.0 && f.second < 0.97 * f.score && f.centers_mm.size() == n;
  };
  const FitResult fm = fit_chain(main_part, ctx, prof, path, params, vis_lo, vis_hi);
  if (!unambiguous(fm, main_part.stents.size())) return;
  for (std::size_t k = 0; k < main_at.size(); ++k) {
    c.center_mm[main_at[k]] = fm.centers_mm[k];
    c.stent_ambiguous[main_at[k]] = 0;
  }
  const auto& last = ctx.stents[static_cast<std::size_t>(main_part.stents.back())];
  const double main_end = fm.centers_mm.back() + 0.5 * last.height_mm;
  Profile beyond = prof;
  for (std::size_t b = 0; b < beyond.counts.size(); ++b)
    if (beyond.s0 + (static_cast<double>(b) + 1.0) * kBinMm <= main_end) beyond.counts[b] = 0.0;
  for (std::size_t b = 0; b < beyond.counts.size(); ++b) beyond.prefix[b + 1] = beyond.prefix[b] + beyond.counts[b];
  const FitResult fl = fit_chain(leg, ctx, beyond, path, params, std::max(vis_lo, main_end), vis_hi);
  if (!unambiguous(fl, leg.stents.size()) || fl.centers_mm.front() < main_end) return;
  for (std::size_t k = 0; k < leg_at.size(); ++k) {
    c.center_mm[leg_at[k]] = fl.centers_mm[k];
    c.stent_ambiguous[leg_at[k]] = 0;
  }
}

// Wire density between rings i and i+1 of a single-branch chain, measured along a boundary
// fitted in the image rather than straight across the line: a ring tilted on its own has
// its apex row tilted too, so the straight boundary crosses its apices although the rings
// are visibly apart. Each ring's apex row is a line s = a + b·lateral fitted to the
// extreme arc lengths of its wire per lateral bin (ring i: the largest, ring i+1: the
// smallest), refitted to the points on the far side of the first fit (the apices, not the
// struts between them); the boundary is the mean of the two rows. The density is the wire
// of *both* rings within a thin band along it (twice the smaller ring's count: one ring's
// apex tips alone reaching the band are that ring protruding, not two rings meeting),
// relative to the rings' own density (the same scale as the straight split's): apex rows
// that interleave put wire of both rings in the band and are still refused. Replaces
// `c.boundary_density[i]` where it is lower.
void fitted_gap_densities(Chain& c, const DetectionContext& ctx, const Profile& resolved,
                          const std::vector<int>& owner, const std::vector<std::vector<char>>& candidate,
                          const std::vector<std::vector<float>>& s_lo, const std::vector<std::vector<float>>& s_hi,
                          const std::vector<std::vector<float>>& lateral) {
  const std::size_t p = static_cast<std::size_t>(c.path);
  for (std::size_t i = 0; i + 1 < c.stents.size(); ++i) {
    const int sa = c.stents[i], sb = c.stents[i + 1];
    double ppm = 0.0;
    path_point_at(ctx.paths[p], c.boundary_mm[i], &ppm);
    if (!(ppm > 0.0)) continue;
    const double bin_px = ppm;  // lateral bins of 1 mm: a few pixels of one strut each
    const double r_mm = 0.5 * std::max(ctx.stents[static_cast<std::size_t>(sa)].diameter_mm,
                                       ctx.stents[static_cast<std::size_t>(sb)].diameter_mm);
    const int nb = 2 * static_cast<int>(std::ceil(1.2 * r_mm)) + 1, half = nb / 2;
    std::vector<double> top(static_cast<std::size_t>(nb), -kFar), bottom(static_cast<std::size_t>(nb), kFar);
    auto resolved_s = [&](std::size_t k, double mid) -> double {
      return std::abs(s_lo[p][k] - mid) <= std::abs(s_hi[p][k] - mid) ? s_lo[p][k] : s_hi[p][k];
    };
    const double ca = c.center_mm[i], cb = c.center_mm[i + 1];
    auto lat_bin = [&](std::size_t k) { return static_cast<int>(std::lround(lateral[p][k] / bin_px)) + half; };
    for (std::size_t k = 0; k < owner.size(); ++k) {
      if (!candidate[p][k] || (owner[k] != sa && owner[k] != sb)) continue;
      const int b = lat_bin(k);
      if (b < 0 || b >= nb) continue;
      if (owner[k] == sa) top[static_cast<std::size_t>(b)] = std::max(top[static_cast<std::size_t>(b)], resolved_s(k, ca));
      else bottom[static_cast<std::size_t>(b)] = std::min(bottom[static_cast<std::size_t>(b)], resolved_s(k, cb));
    }
    // Least-squares line s = a + b·x through the given rows' points; `side` > 0 keeps,
    // on the refit, the points above the first line (ring i's apices), < 0 below.
    auto fit_row = [&](const std::vector<double>& row, int side, double& a, double& b) {
      bool ok = false;
      for (int pass = 0; pass < 2; ++pass) {
        double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (int j = 0; j < nb; ++j) {
          const double y = row[static_cast<std::size_t>(j)];
          if (!std::isfinite(y)) continue;
          const double x = (j - half) * bin_px;
          if (pass == 1 && side * (y - (a + b * x)) < 0.0) continue;
          n += 1; sx += x; sy += y; sxx += x * x; sxy += x * y;
        }
        const double det = n * sxx - sx * sx;
        if (n < 3 || std::abs(det) < 1e-9) return ok;
        b = (n * sxy - sx * sy) / det;
        a = (sy - b * sx) / n;
        ok = true;
      }
      return ok;
    };
    double aa = 0, ba = 0, ab = 0, bb = 0;
    if (!fit_row(top, +1, aa, ba) || !fit_row(bottom, -1, ab, bb)) continue;
    const double a0 = 0.5 * (aa + ab), b0 = 0.5 * (ba + bb);
    // Band ±0.5 mm: the straight split's Gaussian (σ = 0.5 mm) spans about the same.
    const double band_mm = 0.5;
    double in_a = 0.0, in_b = 0.0;
    for (std::size_t k = 0; k < owner.size(); ++k) {
      if (!candidate[p][k] || (owner[k] != sa && owner[k] != sb)) continue;
      const double s = resolved_s(k, owner[k] == sa ? ca : cb);
      if (std::abs(s - (a0 + b0 * lateral[p][k])) <= band_mm) (owner[k] == sa ? in_a : in_b) += 1.0;
    }
    const double in_band = 2.0 * std::min(in_a, in_b);
    const double ha = ctx.stents[static_cast<std::size_t>(sa)].height_mm;
    const double hb = ctx.stents[static_cast<std::size_t>(sb)].height_mm;
    const double own = (resolved.mass(ca - 0.5 * ha, ca + 0.5 * ha) + resolved.mass(cb - 0.5 * hb, cb + 0.5 * hb)) /
                       ((ha + hb) / kBinMm);
    if (!(own > 0.0)) continue;
    const double density = in_band / (2.0 * band_mm / kBinMm) / own;
    c.boundary_density[i] = std::min(c.boundary_density[i], density);
  }
}

// A wire piece beside a ring: a separate wire component (its part on the stent) lying wholly
// farther across the line, on one side, than all the rest of the stent's wire. A ring's own
// pieces overlap its others' lateral range (its side wall is where its struts turn, and those
// reach it); a vertebral pedicle's oval rim just outside the ring's wall, given to the ring by
// its arc length, does not (tube seed 1's distal ring: 113 px there, 7 px off, d 20 % wide).
// "Wholly": overlapping the rest by less than a pixel (lateral offsets are of pixel centres;
// fenestrated seed 3 ring 4's rim piece overlaps by 0.4 px, ring 1's own wall pieces by 1.7).
// Under a fifth of the stent's pixels only (a ring's body is not beside itself). Left out of
// the stent's pixels like the radius trim's (`off_stent`); the statuses still see it, and
// `beside_ring` marks it for the device check (detection.cpp).
void trim_pieces_beside(const Chain& c, const WireMap& map, const std::vector<int>& owner,
                        const std::vector<float>& lateral, const std::vector<int>& pixels,
                        std::vector<char>& off_stent, std::vector<char>& beside_ring) {
  for (const int st : c.stents) {
    std::map<int, std::array<double, 3>> pieces;  // component -> {pixels, min lateral, max lateral}
    int total = 0;
    for (std::size_t k = 0; k < owner.size(); ++k) {
      if (owner[k] != st || off_stent[k]) continue;
      auto& a = pieces.try_emplace(map.component[static_cast<std::size_t>(pixels[k])],
                                   std::array<double, 3>{0.0, kFar, -kFar}).first->second;
      a[0] += 1.0;
      a[1] = std::min<double>(a[1], lateral[k]);
      a[2] = std::max<double>(a[2], lateral[k]);
      ++total;
    }
    if (pieces.size() < 2) continue;
    std::vector<int> beside;
    for (const auto& [comp, a] : pieces) {
      if (a[0] >= 0.2 * total) continue;
      double lo = kFar, hi = -kFar;
      for (const auto& [other, b] : pieces)
        if (other != comp) { lo = std::min(lo, b[1]); hi = std::max(hi, b[2]); }
      if (a[1] > hi - 1.0 || a[2] < lo + 1.0) beside.push_back(comp);
    }
    for (std::size_t k = 0; k < owner.size(); ++k)
      if (owner[k] == st &&
          std::find(beside.begin(), beside.end(), map.component[static_cast<std::size_t>(pixels[k])]) != beside.end())
        off_stent[k] = beside_ring[k] = 1;
  }
}

}  // namespace

double lumen_radius_at(const ProjectedPath& path, double s_mm, double fallback) {
  if (path.radius_mm.empty()) return fallback;
  const auto& a = path.arc_mm;
  const auto it = std::upper_bound(a.begin(), a.end(), s_mm);
  const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - a.begin()), 1, a.size() - 1) - 1;
  const double len = a[i + 1] - a[i];
  const double t = len > 0.0 ? std::clamp((s_mm - a[i]) / len, 0.0, 1.0) : 0.0;
  return path.radius_mm[i] + t * (path.radius_mm[i + 1] - path.radius_mm[i]);
}

Vec2 path_point_at(const ProjectedPath& path, double s_mm, double* px_per_mm) {
  const auto& a = path.arc_mm;
  const auto it = std::upper_bound(a.begin(), a.end(), s_mm);
  const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - a.begin()), 1, a.size() - 1) - 1;
  const double len = a[i + 1] - a[i];
  const double t = len > 0.0 ? std::clamp((s_mm - a[i]) / len, 0.0, 1.0) : 0.0;
  if (px_per_mm) *px_per_mm = path.px_per_mm[i] + t * (path.px_per_mm[i + 1] - path.px_per_mm[i]);
  return path.points_px[i] + t * (path.points_px[i + 1] - path.points_px[i]);
}

std::vector<StentRegion> separate_stents(const WireMap& map, const DetectionContext& given,
                                         const DetectionParams& params) {
  DetectionContext ctx = given;
  const std::size_t n_stents = ctx.stents.size();
  const std::size_t n_paths = ctx.paths.size();
  std::vector<StentRegion> regions(n_stents);
  const bool single_branch = ctx.branches.size() == 1;

  std::vector<int> pixels;
  for (std::size_t g = 0; g < map.wire.size(); ++g)
    if (map.wire[g]) pixels.push_back(static_cast<int>(g));

  // --- arc length of every wire pixel on every path; candidate paths are the nearest one
  // and those within a tie tolerance (in the trunk the lines to both outlets coincide).
  double max_radius_mm = 0.0;
  for (const auto& st : ctx.stents) max_radius_mm = std::max(max_radius_mm, 0.5 * st.diameter_mm);
  const double ppm = typical_px_per_mm(ctx);
  const double tie_px = std::max(2.0, 0.75 * ppm);
  const double reach_px = params.band_factor * max_radius_mm * ppm * 1.2 + 2.0;
  std::vector<std::vector<float>> s_lo(n_paths), s_hi(n_paths), d(n_paths), lateral(n_paths);
  auto parameterise_all = [&] {  // (each line's own outputs: one line per core)
    for_each_index(n_paths, [&](std::size_t p, std::size_t) {
      parameterise(map, ctx.paths[p], pixels, max_radius_mm, s_lo[p], s_hi[p], d[p], &lateral[p]);
    });
  };
  // Each line onto the device's own route, twice (the second pass sees the wire the first
  // one brought within reach).
  for (int iter = 0; iter < 2; ++iter) {
    parameterise_all();
    for_each_index(n_paths, [&](std::size_t p, std::size_t) {  // (each line its own)
      std::vector<char> use(pixels.size(), 0);
      for (std::size_t k = 0; k < pixels.size(); ++k) {
        float dmin = kFar;
        for (std::size_t q = 0; q < n_paths; ++q) dmin = std::min(dmin, d[q][k]);
        use[k] = d[p][k] <= reach_px && d[p][k] <= dmin + tie_px;
      }
      recentre_path(ctx.paths[p], s_lo[p], s_hi[p], lateral[p], use, max_radius_mm, single_branch);
    });
  }
  parameterise_all();
  std::vector<std::vector<char>> candidate(n_paths, std::vector<char>(pixels.size(), 0));
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    float dmin = kFar;
    for (std::size_t p = 0; p < n_paths; ++p) dmin = std::min(dmin, d[p][k]);
    for (std::size_t p = 0; p < n_paths; ++p)
      candidate[p][k] = d[p][k] <= dmin + tie_px && d[p][k] <= reach_px;
  }

  std::vector<Profile> profiles(n_paths);
  for (std::size_t p = 0; p < n_paths; ++p) {
    auto& prof = profiles[p];
    prof.s0 = ctx.paths[p].arc_mm.front();
    const std::size_t bins = static_cast<std::size_t>(std::ceil((ctx.paths[p].arc_mm.back() - prof.s0) / kBinMm)) + 1;
    prof.counts.assign(bins, 0.0);
    // Each pixel counts half at each of its two candidate arc lengths (front, back).
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      if (!candidate[p][k]) continue;
      for (const float x : {s_lo[p][k], s_hi[p][k]}) {
        const int b = prof.bin(x);
        if (b >= 0 && b < static_cast<int>(bins)) prof.counts[static_cast<std::size_t>(b)] += 0.5;
      }
    }
    prof.prefix.assign(bins + 1, 0.0);
    for (std::size_t i = 0; i < bins; ++i) prof.prefix[i + 1] = prof.prefix[i] + prof.counts[i];
  }

  // --- chains: the main branch continued by each other branch, fitted on one path each.
  std::vector<Chain> chains;
  const auto& main_stents = ctx.branches.front().stents;
  for (std::size_t b = 1; b < ctx.branches.size(); ++b) {
    if (ctx.branches[b].stents.empty()) continue;
    Chain c;
    c.stents = main_stents;
    c.stents.insert(c.stents.end(), ctx.branches[b].stents.begin(), ctx.branches[b].stents.end());
    chains.push_back(std::move(c));
  }
  if (chains.empty()) {
    Chain c;
    c.stents = main_stents;
    chains.push_back(std::move(c));
  }
  // Visible part of each line: arc lengths of its points inside the image.
  std::vector<double> vis_lo(n_paths, std::numeric_limits<double>::infinity());
  std::vector<double> vis_hi(n_paths, -std::numeric_limits<double>::infinity());
  for (std::size_t p = 0; p < n_paths; ++p) {
    const auto& path = ctx.paths[p];
    for (std::size_t k = 0; k < path.points_px.size(); ++k) {
      const Vec2& q = path.points_px[k];
      if (q.x() < -0.5 || q.y() < -0.5 || q.x() > map.width - 0.5 || q.y() > map.height - 0.5) continue;
      vis_lo[p] = std::min(vis_lo[p], path.arc_mm[k]);
      vis_hi[p] = std::max(vis_hi[p], path.arc_mm[k]);
    }
  }
  // Every chain on every line (independent template searches, one per core).
  std::vector<std::vector<FitResult>> fits(chains.size(), std::vector<FitResult>(n_paths));
  for_each_index(chains.size() * n_paths, [&](std::size_t k, std::size_t) {
    const std::size_t c = k / n_paths, p = k % n_paths;
    fits[c][p] = fit_chain(chains[c], ctx, profiles[p], ctx.paths[p], params, vis_lo[p], vis_hi[p]);
  });
  // Chains to paths: distinct paths when there are enough, best total template score.
  const bool distinct = n_paths >= chains.size();
  std::vector<int> assign(chains.size(), 0), best_assign;
  double best_total = -std::numeric_limits<double>::infinity();
  for (;;) {
    bool ok = true;
    if (distinct)
      for (std::size_t a = 0; a < chains.size() && ok; ++a)
        for (std::size_t b = a + 1; b < chains.size(); ++b) ok = ok && assign[a] != assign[b];
    if (ok) {
      double total = 0.0;
      for (std::size_t c = 0; c < chains.size(); ++c) total += fits[c][static_cast<std::size_t>(assign[c])].score;
      if (total > best_total) { best_total = total; best_assign = assign; }
    }
    std::size_t i = 0;
    while (i < assign.size() && ++assign[i] == static_cast<int>(n_paths)) assign[i++] = 0;
    if (i == assign.size()) break;
  }

  // Each chain's centres and boundaries (its own outputs only: one chain per core).
  for_each_index(chains.size(), [&](std::size_t ci, std::size_t) {
    Chain& c = chains[ci];
    c.path = best_assign[ci];
    const FitResult& f = fits[ci][static_cast<std::size_t>(c.path)];
    c.score = f.score;
    c.second_score = f.second;
    // Identical, evenly spaced stents make a template shifted by one stent almost as good
    // when wire is missing at an end; 3 % is well above the score noise of one ring's
    // broken pixels and well below the loss of a whole ring (> 1/N of the score).
    c.ambiguous = !(f.score > 0.0) || f.second >= 0.97 * f.score;
    const Profile& prof = profiles[static_cast<std::size_t>(c.path)];
    const Profile smooth = smoothed(prof);
    const std::size_t m = c.stents.size();
    c.center_mm = f.centers_mm;
    if (c.center_mm.size() != m) {  // no alignment at all (a line shorter than a spacing)
      c.ambiguous = true;
      c.center_mm.clear();
      for (std::size_t i = 0; i < m; ++i)
        c.center_mm.push_back(ctx.paths[static_cast<std::size_t>(c.path)].arc_mm.front() +
                              ctx.stents[static_cast<std::size_t>(c.stents[i])].position_mm);
    }
    if (single_branch) {
      const std::vector<double> spanned = span_fit(c, ctx, prof, vis_lo[static_cast<std::size_t>(c.path)],
                                                   vis_hi[static_cast<std::size_t>(c.path)]);
      if (spanned.size() == m) {
        c.center_mm = spanned;
        c.ambiguous = false;
        c.spanned = true;
      }
    }
    c.stent_ambiguous.assign(m, c.ambiguous ? 1 : 0);
    if (c.ambiguous && c.center_mm.size() == m) refit_parts(c, ctx, prof, params, vis_lo[static_cast<std::size_t>(c.path)],
                                                          vis_hi[static_cast<std::size_t>(c.path)]);
    auto height = [&](std::size_t i) { return ctx.stents[static_cast<std::size_t>(c.stents[i])].height_mm; };
    c.boundary_mm = locate_boundaries(c, ctx, smooth);
    c.low_mm = c.center_mm.front() - height(0);  // half a height of margin past each end
    c.high_mm = c.center_mm.back() + height(m - 1);
    if (c.spanned) {
      // The end rings' centres are known from the device's span, and a Z-ring grows (when
      // compressed) at most to its strut's length, sqrt(h² + (πD/8)²) for ≥ 4 peaks: wire
      // farther past the ends is not the device's (vertebral pedicles' rims beyond it).
      auto half_reach = [&](std::size_t i) {
        const auto& st = ctx.stents[static_cast<std::size_t>(c.stents[i])];
        return 0.5 * std::hypot(st.height_mm, M_PI * st.diameter_mm / 8.0) + ctx.wire_diameter_mm;
      };
      c.low_mm = c.center_mm.front() - half_reach(0);
      c.high_mm = c.center_mm.back() + half_reach(m - 1);
    }
  });

  // The resolved profile of a chain: every assigned pixel once, at the one of its two
  // candidate arc lengths nearer its stent's fitted centre.
  auto resolved_profile = [&](const Chain& c, const std::vector<int>& own) {
    const std::size_t p = static_cast<std::size_t>(c.path);
    Profile resolved = profiles[p];
    std::fill(resolved.counts.begin(), resolved.counts.end(), 0.0);
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      if (own[k] < 0 || !candidate[p][k]) continue;
      const auto it = std::find(c.stents.begin(), c.stents.end(), own[k]);
      if (it == c.stents.end()) continue;
      const double mid = c.center_mm[static_cast<std::size_t>(it - c.stents.begin())];
      const double x = std::abs(s_lo[p][k] - mid) <= std::abs(s_hi[p][k] - mid) ? s_lo[p][k] : s_hi[p][k];
      const int bin = resolved.bin(x);
      if (bin >= 0 && bin < static_cast<int>(resolved.counts.size())) resolved.counts[static_cast<std::size_t>(bin)] += 1.0;
    }
    for (std::size_t i = 0; i < resolved.counts.size(); ++i) resolved.prefix[i + 1] = resolved.prefix[i] + resolved.counts[i];
    return resolved;
  };

  // Two passes: the boundaries from the two-candidate profile (where a tilted ring's
  // wrong candidates smear into the gaps), then from the resolved profile.
  // Wire-map pixel -> index into `pixels`, for the walks along the wire below (one buffer:
  // a full-size allocation per walk cost page faults worth ~50 ms per view on this VM).
  std::vector<int> index_of(map.wire.size(), -1);
  for (std::size_t k = 0; k < pixels.size(); ++k) index_of[static_cast<std::size_t>(pixels[k])] = static_cast<int>(k);
  std::vector<int> owner(pixels.size(), -1);
  std::vector<std::pair<int, int>> ambiguous(pixels.size(), {-1, -1});
  std::vector<char> firm(pixels.size(), 0);  // both candidates on the owner's interval
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1)
      for (Chain& c : chains) c.boundary_mm = locate_boundaries(c, ctx, smoothed(resolved_profile(c, owner)));
  // --- each pixel to a stent: the first chain whose path is a candidate for the pixel.
  // Its two candidate arc lengths name one stent, or two (a front wire of one ring over a
  // back wire of its neighbour): those are resolved along the wire below.
  std::fill(owner.begin(), owner.end(), -1);
  std::fill(firm.begin(), firm.end(), 0);
  std::fill(ambiguous.begin(), ambiguous.end(), std::pair{-1, -1});
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    for (const Chain& c : chains) {
      const std::size_t p = static_cast<std::size_t>(c.path);
      if (!candidate[p][k]) continue;
      auto stent_at = [&](double x) {
        if (x < c.low_mm || x >= c.high_mm) return -1;
        const std::size_t i = static_cast<std::size_t>(
            std::upper_bound(c.boundary_mm.begin(), c.boundary_mm.end(), x) - c.boundary_mm.begin());
        return c.stents[i];
      };
      const int a = stent_at(s_lo[p][k]), b = stent_at(s_hi[p][k]);
      if (a < 0 && b < 0) continue;
      if (a == b || a < 0 || b < 0) {
        owner[k] = std::max(a, b);
        firm[k] = a == b;
      } else {
        ambiguous[k] = {a, b};
      }
      break;
    }
  }
  // Ambiguous pixels take the label of the nearest unambiguous wire pixel along the wire
  // (breadth-first over 8-connected wire pixels, among their two candidates): a ring's
  // wire is continuous, so its front arc keeps its label through its neighbour's back arc.
  {
    std::vector<int> frontier;
    for (std::size_t k = 0; k < pixels.size(); ++k)
      if (owner[k] >= 0) frontier.push_back(static_cast<int>(k));
    while (!frontier.empty()) {
      std::vector<int> next;
      for (int k : frontier) {
        const int u = pixels[static_cast<std::size_t>(k)] % map.width, v = pixels[static_cast<std::size_t>(k)] / map.width;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            if ((du == 0 && dv == 0) || u + du < 0 || v + dv < 0 || u + du >= map.width || v + dv >= map.height) continue;
            const int j = index_of[static_cast<std::size_t>(u + du + map.width * (v + dv))];
            if (j < 0 || owner[static_cast<std::size_t>(j)] >= 0) continue;
            const auto [a, b] = ambiguous[static_cast<std::size_t>(j)];
            const int lab = owner[static_cast<std::size_t>(k)];
            if (lab != a && lab != b) continue;
            // Follow the wire, not a crossing one: neighbours within 30° of direction
            // (a ring's front and back struts cross at larger angles).
            double turn = std::abs(map.orientation[static_cast<std::size_t>(pixels[static_cast<std::size_t>(k)])] -
                                   map.orientation[static_cast<std::size_t>(pixels[static_cast<std::size_t>(j)])]);
            turn = std::min(turn, M_PI - turn);
            if (turn > M_PI / 6.0) continue;
            owner[static_cast<std::size_t>(j)] = lab;
            next.push_back(j);
          }
      }
      frontier.swap(next);
    }
  }

  }

  // --- connected components vote: a component (almost) all on one stent goes to it whole
  // (a tilted ring's ellipse may cross the arc-length boundary without touching the next
  // ring); a component shared by chain neighbours marks their boundary as merged.
  std::map<int, std::map<int, int>> votes;  // component -> stent -> pixels
  for (std::size_t k = 0; k < pixels.size(); ++k)
    ++votes[map.component[static_cast<std::size_t>(pixels[k])]][owner[k]];
  std::map<int, int> majority;
  std::vector<std::pair<int, int>> merged;  // stent pairs whose wires form one component
  for (const auto& [comp, by_stent] : votes) {
    int total = 0, top = -1, top_n = 0;
    for (const auto& [st, cnt] : by_stent) {
      if (st < 0) continue;
      total += cnt;
      if (cnt > top_n) { top_n = cnt; top = st; }
    }
    if (top < 0) continue;
    // 80 %: a ring's ellipse protruding past a boundary puts well under a fifth of its
    // wire beyond it; two merged rings share a component far more evenly.
    if (top_n >= 0.8 * total) { majority[comp] = top; continue; }
    for (const auto& [a, na] : by_stent)
      for (const auto& [b, nb] : by_stent)
        if (a >= 0 && b > a && na >= 0.05 * total && nb >= 0.05 * total) merged.emplace_back(a, b);
  }
  // The whole component goes to its majority, except the pixels whose two arc-length
  // candidates both name another stent of the same branch: a protruding ellipse of the
  // majority's ring would have one candidate on it; those are a neighbour's wire touching
  // this ring. (Across branches the arc lengths are on different lines and the majority
  // decides, as the legs' lines coincide near the fork.)
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const auto it = majority.find(map.component[static_cast<std::size_t>(pixels[k])]);
    if (it == majority.end()) continue;
    const bool neighbours_on_a_branch =
        owner[k] >= 0 && ctx.stents[static_cast<std::size_t>(owner[k])].branch == ctx.stents[static_cast<std::size_t>(it->second)].branch;
    if (owner[k] >= 0 && owner[k] != it->second && !(firm[k] && neighbours_on_a_branch)) owner[k] = it->second;
    else if (owner[k] < 0) owner[k] = it->second;
  }
  // A stent's wire lies on its cylinder: a pixel farther across its line than the stent's
  // radius held by the wall (the smaller of its own and the lumen's there; +10 % for the
  // route's recentring error, + a wire's width) or past the device's ends is not its wire
  // (a neighbour's protruding side, clutter): it is left out of the stent's pixels — but it
  // stays in `owner` for the statuses below, which must still see the wire that joins
  // neighbours (tube seed 1: trimmed, stent 1 looked separable with 7 % of other wires).
  // Single-branch devices only: on a bifurcated one the wire so trimmed is what tells the diameter check that a
  // region holds the other leg's wire (low-dose seed 3: 12 % of stent 4 on other wires).
  std::vector<char> off_stent(pixels.size(), 0);
  if (single_branch) {
    std::vector<int> stent_path(n_stents, -1);
    std::vector<const Chain*> stent_chain(n_stents, nullptr);
    for (const Chain& c : chains)
      for (const int st : c.stents)
        if (stent_path[static_cast<std::size_t>(st)] < 0) {
          stent_path[static_cast<std::size_t>(st)] = c.path;
          stent_chain[static_cast<std::size_t>(st)] = &c;
        }
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      if (owner[k] < 0) continue;
      const auto& st = ctx.stents[static_cast<std::size_t>(owner[k])];
      const std::size_t p = static_cast<std::size_t>(stent_path[static_cast<std::size_t>(owner[k])]);
      const double mid = 0.5 * (s_lo[p][k] + s_hi[p][k]);
      double k_ppm = 0.0;
      path_point_at(ctx.paths[p], mid, &k_ppm);
      // The wall holds the ring: no wider than the lumen there (its inscribed radius).
      const double held_mm = std::min(0.5 * st.diameter_mm, lumen_radius_at(ctx.paths[p], mid, 0.5 * st.diameter_mm));
      const double limit = 1.1 * held_mm * k_ppm + std::max(1.0, ctx.wire_diameter_mm * k_ppm) + 1.0;
      // Past the device's ends (both candidates): given by a component's vote only, e.g. a
      // pedicle's rim touching the first ring's apex.
      const Chain& c = *stent_chain[static_cast<std::size_t>(owner[k])];
      const bool beyond = std::max(s_lo[p][k], s_hi[p][k]) < c.low_mm || std::min(s_lo[p][k], s_hi[p][k]) >= c.high_mm;
      if (std::abs(lateral[p][k]) > limit || beyond) off_stent[k] = 1;
    }
  }
  // Islands: the arc-length boundary between neighbours is straight across the line, but a
  // ring tilted on its own crosses it with its apex row, and that apex's pixels get the
  // neighbour's label although they touch only the ring's own wire. A piece of one label
  // (8-connected) that touches exactly one other label and holds under a fifth of its
  // label's pixels (a ring's body is one piece holding most of them) goes to that label.
  // Before the statuses, which then see the corrected wire (fenestrated seed 2: 5.6 -> 0.8 px).
  if (single_branch) {
    std::vector<int> per_stent(n_stents, 0);
    for (std::size_t k = 0; k < pixels.size(); ++k)
      if (owner[k] >= 0) ++per_stent[static_cast<std::size_t>(owner[k])];
    std::vector<char> seen(pixels.size(), 0);
    std::vector<int> piece, stack;
    for (std::size_t k0 = 0; k0 < pixels.size(); ++k0) {
      if (owner[k0] < 0 || seen[k0]) continue;
      const int lab = owner[k0];
      piece.clear();
      stack.assign(1, static_cast<int>(k0));
      seen[k0] = 1;
      std::map<int, int> touching;
      while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        piece.push_back(k);
        const int u = pixels[static_cast<std::size_t>(k)] % map.width, v = pixels[static_cast<std::size_t>(k)] / map.width;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du) {
            if ((du == 0 && dv == 0) || u + du < 0 || v + dv < 0 || u + du >= map.width || v + dv >= map.height) continue;
            const int j = index_of[static_cast<std::size_t>(u + du + map.width * (v + dv))];
            if (j < 0 || owner[static_cast<std::size_t>(j)] < 0) continue;
            if (owner[static_cast<std::size_t>(j)] != lab) { ++touching[owner[static_cast<std::size_t>(j)]]; continue; }
            if (!seen[static_cast<std::size_t>(j)]) { seen[static_cast<std::size_t>(j)] = 1; stack.push_back(j); }
          }
      }
      if (touching.size() == 1 && piece.size() < 0.2 * per_stent[static_cast<std::size_t>(lab)])
        for (int k : piece) owner[static_cast<std::size_t>(k)] = touching.begin()->first;
    }
  }
  std::vector<char> beside_ring(pixels.size(), 0);
  if (single_branch)
    trim_pieces_beside(chains.front(), map, owner, lateral[static_cast<std::size_t>(chains.front().path)], pixels,
                       off_stent, beside_ring);
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    if (owner[k] < 0) continue;
    if (!off_stent[k]) regions[static_cast<std::size_t>(owner[k])].pixels.push_back(pixels[k]);
    else if (beside_ring[k]) regions[static_cast<std::size_t>(owner[k])].beside_pixels.push_back(pixels[k]);
  }
  // Pixels labelled by wire continuity only (either candidate possible) inside a wire
  // component shared with another stent: there the continuity may have crossed from one
  // ring into the other. In a component of its own the continuity is the ring itself.
  std::map<int, std::map<int, int>> comp_owners;  // component -> stent -> pixels
  for (std::size_t k = 0; k < pixels.size(); ++k)
    if (owner[k] >= 0) ++comp_owners[map.component[static_cast<std::size_t>(pixels[k])]][owner[k]];
  std::map<int, bool> shared;
  for (const auto& [comp, by] : comp_owners) {
    int total = 0, big = 0;
    for (const auto& [st, cnt] : by) total += cnt;
    for (const auto& [st, cnt] : by) big += cnt >= 0.05 * total;
    shared[comp] = big >= 2;
  }
  std::vector<int> by_continuity(n_stents, 0);
  for (std::size_t k = 0; k < pixels.size(); ++k)
    if (owner[k] >= 0 && ambiguous[k].first >= 0 && shared[map.component[static_cast<std::size_t>(pixels[k])]])
      ++by_continuity[static_cast<std::size_t>(owner[k])];

  // --- wire density at each split, on the *resolved* profile: rings that only overlap in
  // projection (tilted view) leave a gap there; rings whose apices interleave do not.
  for (Chain& c : chains) {
    const Profile resolved = resolved_profile(c, owner);
    const Profile smooth = smoothed(resolved);
    for (std::size_t i = 0; i + 1 < c.stents.size(); ++i) {
      const double ha = ctx.stents[static_cast<std::size_t>(c.stents[i])].height_mm;
      const double hb = ctx.stents[static_cast<std::size_t>(c.stents[i + 1])].height_mm;
      const double own = (resolved.mass(c.center_mm[i] - 0.5 * ha, c.center_mm[i] + 0.5 * ha) +
                          resolved.mass(c.center_mm[i + 1] - 0.5 * hb, c.center_mm[i + 1] + 0.5 * hb)) /
                         ((ha + hb) / kBinMm);
      c.boundary_density.push_back(own > 0.0 ? smooth.at(c.boundary_mm[i]) / own : 0.0);
    }
    if (single_branch) fitted_gap_densities(c, ctx, resolved, owner, candidate, s_lo, s_hi, lateral);
  }

  // --- per-stent geometry priors and statuses.
  for (const Chain& c : chains) {
    const auto& path = ctx.paths[static_cast<std::size_t>(c.path)];
    for (std::size_t i = 0; i < c.stents.size(); ++i) {
      StentRegion& r = regions[static_cast<std::size_t>(c.stents[i])];
      if (r.path >= 0) continue;  // main stents: first chain wins, as for the pixels
      const double h = ctx.stents[static_cast<std::size_t>(c.stents[i])].height_mm;
      r.path = c.path;
      r.s_center_mm = c.center_mm[i];
      r.center_px = path_point_at(path, c.center_mm[i]);
      r.s_low_mm = i == 0 ? c.low_mm : c.boundary_mm[i - 1];
      r.s_high_mm = i + 1 == c.stents.size() ? c.high_mm : c.boundary_mm[i];
      const Vec2 a = path_point_at(path, c.center_mm[i] - 0.5 * h);
      const Vec2 b = path_point_at(path, c.center_mm[i] + 0.5 * h, nullptr);
      path_point_at(path, c.center_mm[i], &r.px_per_mm);
      if ((b - a).norm() > 1e-6) r.axis_prior_px = (b - a).normalized();
      // Projected length = h · ppm · cos α for a line tilted out of the image plane by α.
      const double cos_a = std::clamp((b - a).norm() / (h * r.px_per_mm), 0.0, 1.0);
      r.sin_tilt = std::sqrt(1.0 - cos_a * cos_a);
      // The widest lumen over the stent's height (with the line points bracketing it).
      for (std::size_t j = 0; j < path.radius_mm.size(); ++j) {
        const bool before = j + 1 < path.arc_mm.size() && path.arc_mm[j + 1] < c.center_mm[i] - 0.5 * h;
        const bool after = j > 0 && path.arc_mm[j - 1] > c.center_mm[i] + 0.5 * h;
        if (!before && !after) r.lumen_radius_mm = std::max(r.lumen_radius_mm, path.radius_mm[j]);
      }
      if (c.stent_ambiguous[i])
        r.reason = cat("the device's position along centerline line ", c.path,
                       " is ambiguous (template fit score ", fixed(c.score, 0), ", runner-up ",
                       fixed(c.second_score, 0), " half a stent or more away)");
    }
    for (const auto& [a, b] : merged) {
      const auto ia = std::find(c.stents.begin(), c.stents.end(), a);
      const auto ib = std::find(c.stents.begin(), c.stents.end(), b);
      if (ia == c.stents.end() || ib == c.stents.end() || ib - ia != 1) continue;
      const double density = c.boundary_density[static_cast<std::size_t>(ia - c.stents.begin())];
      if (density <= params.max_boundary_density) continue;
      for (const auto& [self, other] : {std::pair{a, b}, std::pair{b, a}}) {
        auto& r = regions[static_cast<std::size_t>(self)];
        if (r.reason.empty())
          r.reason = cat("its wires merge with those of stent ", other,
                         " in projection (wire density at the split ", fixed(100.0 * density, 0),
                         " % of the stents' own); cannot be separated");
      }
    }
    // No clear gap at a split whose neighbour cannot be separated: nothing in the image
    // confirms where this stent ends (a gap would), so its outline may hold the neighbour's
    // wire. Clear: at most a tenth of the stents' own density (a few crossing or noise pixels).
    for (std::size_t i = 0; i + 1 < c.stents.size(); ++i) {
      if (c.boundary_density[i] <= 0.1) continue;
      for (const auto& [self, other] : {std::pair{c.stents[i], c.stents[i + 1]}, std::pair{c.stents[i + 1], c.stents[i]}}) {
        auto& r = regions[static_cast<std::size_t>(self)];
        if (r.reason.empty() && !regions[static_cast<std::size_t>(other)].reason.empty())
          r.reason = cat("no gap between it and stent ", other, " (wire density at the split ",
                         fixed(100.0 * c.boundary_density[i], 0), " % of the stents' own), which cannot be separated");
      }
    }
  }
  // Wires of stents on different branches (side-by-side legs) forming one component: the
  // split between them is by nearest centerline line only, which nothing checks.
  for (const auto& [a, b] : merged) {
    const int ba = ctx.stents[static_cast<std::size_t>(a)].branch, bb = ctx.stents[static_cast<std::size_t>(b)].branch;
    if (ba == bb || ba == 0 || bb == 0) continue;
    for (const auto& [self, other] : {std::pair{a, b}, std::pair{b, a}}) {
      auto& r = regions[static_cast<std::size_t>(self)];
      if (r.reason.empty())
        r.reason = cat("its wires touch those of stent ", other, " of another branch in projection; cannot be separated");
    }
  }
  for (std::size_t i = 0; i < n_stents; ++i) {
    StentRegion& r = regions[i];
    if (!r.reason.empty()) continue;
    const auto& st = ctx.stents[i];
    const double lo_vis = vis_lo[static_cast<std::size_t>(r.path)], hi_vis = vis_hi[static_cast<std::size_t>(r.path)];
    const double wire_mm = st.wire_length_mm > 0.0 ? st.wire_length_mm : M_PI * st.diameter_mm;
    // Half the wire may hide behind its own front half in projection.
    const double expected = 0.5 * wire_mm * r.px_per_mm * std::max(1.0, ctx.wire_diameter_mm * r.px_per_mm);
    if (r.s_high_mm < lo_vis || r.s_low_mm > hi_vis) {
      r.reason = cat("outside the field of view (expected at arc length ", fixed(r.s_center_mm),
                     " mm of centerline line ", r.path, ", visible part ", fixed(lo_vis), "..", fixed(hi_vis), " mm)");
    } else if (by_continuity[i] > params.max_continuity_fraction * static_cast<double>(r.pixels.size())) {
      r.reason = cat("it overlaps a neighbour in projection: ", fixed(100.0 * by_continuity[i] / r.pixels.size(), 0),
                     " % of its wire pixels, in wires that touch the neighbour's, could belong to either");
    } else if (static_cast<double>(r.pixels.size()) < params.min_wire_fraction * expected) {
      r.reason = cat("too little wire found where expected (", r.pixels.size(), " px, expected about ",
                     fixed(expected, 0), " px at arc length ", fixed(r.s_center_mm), " mm of centerline line ",
                     r.path, ")");
    }
  }

  // Legs side by side: where a leg's fitted stent lies on the part of its line that another
  // leg's line shares (the trunk, above the fork), the two legs' wires are at the same arc
  // lengths of the same line, and nothing here tells which leg a wire belongs to.
  const double shared_px = 0.25 * ppm * max_radius_mm;
  for (std::size_t i = 0; i < n_stents; ++i) {
    StentRegion& r = regions[i];
    const int branch = ctx.stents[i].branch;
    if (!r.reason.empty() || branch == 0) continue;
    const Vec2 at = path_point_at(ctx.paths[static_cast<std::size_t>(r.path)], r.s_center_mm);
    for (std::size_t j = 0; j < n_stents && r.reason.empty(); ++j) {
      const StentRegion& o = regions[j];
      if (ctx.stents[j].branch == 0 || ctx.stents[j].branch == branch || o.path == r.path || o.path < 0) continue;
      const Vec2 other = path_point_at(ctx.paths[static_cast<std::size_t>(o.path)], r.s_center_mm);
      const bool overlapping = o.s_low_mm < r.s_high_mm && r.s_low_mm < o.s_high_mm;
      if (overlapping && (other - at).norm() < shared_px)
        r.reason = cat("it lies beside stent ", j, " of the other leg where both legs' centerline lines coincide "
                       "(the trunk above the fork): their wires cannot be told apart along the line");
    }
  }

  // A stent that shares wire components with a neighbour which cannot be separated: the
  // boundary between them is unknown, so part of its wire may be the neighbour's. To a fixed
  // point (a stent so reported is itself a neighbour that cannot be separated).
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::string> shares(n_stents);
    for (const auto& [comp, by] : comp_owners)
      for (const auto& [a, na] : by) {
        if (a < 0 || !regions[static_cast<std::size_t>(a)].reason.empty()) continue;
        for (const auto& [b, nb] : by) {
          if (b < 0 || b == a || regions[static_cast<std::size_t>(b)].reason.empty()) continue;
          // 5 %: a ring's own fragments crossing a neighbour's (a few crossings) stay below.
          const double frac =
              static_cast<double>(na) / static_cast<double>(std::max<std::size_t>(1, regions[static_cast<std::size_t>(a)].pixels.size()));
          if (frac > 0.05 && shares[static_cast<std::size_t>(a)].empty())
            shares[static_cast<std::size_t>(a)] =
                cat(fixed(100.0 * frac, 0), " % of its wire pixels are in wires joined to those of stent ", b,
                    ", which cannot be separated; the boundary between them is unknown");
        }
      }
    for (std::size_t i = 0; i < n_stents; ++i)
      if (regions[i].reason.empty() && !shares[i].empty()) {
        regions[i].reason = shares[i];
        changed = true;
      }
  }
  return regions;
}

}  // namespace evar::imaging
