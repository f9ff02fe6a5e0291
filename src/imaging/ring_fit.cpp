#include "imaging/ring_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/log.hpp"
#include "imaging/measure.hpp"
#include "imaging/near_distance.hpp"
#include "imaging/parallel.hpp"

namespace evar::imaging {
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define EVAR_RING_COST_AVX2 1  // RingProblem::cost_at's vectorised loop, taken where the CPU has AVX2
#else
#define EVAR_RING_COST_AVX2 0
#endif

namespace {

constexpr double kPi = 3.14159265358979323846;
// A chain whose place a whole number of stents away scores within this (px², summed over
// its stents) is ambiguous: the measured margins of right places are ≥ 1.4 px² on the
// phantoms' legible views, 0.1–0.2 px² where low dose leaves struts out of the wire map.
constexpr double kAmbiguousPx2 = 0.5;
// du, dv (px), tilt a, tilt b (tan), twist (rad), log radius scale, log height scale, taper
// (radial scale change from the ring's middle to its distal apices), ellipse (two components)
constexpr int kParams = 10;
using Params = std::array<double, kParams>;

// Distance (px) to the nearest wire pixel over the band's box; `far` outside it.
class WireDistance {
public:
  /// Over the band's box, or over `window` (u0, v0, u1, v1 inclusive) within it; with
  /// `faint`, WireMap::faint pixels are wire too.
  WireDistance(const WireMap& map, const std::vector<char>* excluded = nullptr, const std::array<int, 4>* window = nullptr,
               bool faint = false)
      : u0_(map.roi_u0), v0_(map.roi_v0) {
    w_ = map.roi_width;
    h_ = map.roi_height;
    if (window) {
      const int u1 = std::min(u0_ + w_ - 1, (*window)[2]), v1 = std::min(v0_ + h_ - 1, (*window)[3]);
      u0_ = std::max(u0_, (*window)[0]);
      v0_ = std::max(v0_, (*window)[1]);
      w_ = std::max(2, u1 - u0_ + 1);
      h_ = std::max(2, v1 - v0_ + 1);
      u0_ = std::min(u0_, map.width - w_);
      v0_ = std::min(v0_, map.height - h_);
    }
    const std::size_t width = static_cast<std::size_t>(map.width);
    near_distances(w_, h_, [&](int x, int y) {
      const std::size_t g = static_cast<std::size_t>(u0_ + x) + width * static_cast<std::size_t>(v0_ + y);
      return (map.wire[g] || (faint && map.faint[g])) && !(excluded && (*excluded)[g]);
    }, d_);
  }
  // Distances are exact up to kNearDistancePx and that beyond (near_distances). The callers
  // truncate at RingProblem::tau_px or test against near_px, a few px: a bilinear value mixes
  // pixels within √2 px of each other, so where one corner is beyond the bound all four are
  // beyond it less √2, past any truncation below that — the same as with exact distances.
  /// Bilinear distance at (u, v), px; `far` outside the box.
  double at(double u, double v, double far) const {
    const double x = u - u0_, y = v - v0_;
    if (!(x >= 0.0 && y >= 0.0 && x <= w_ - 1.0 && y <= h_ - 1.0)) return far;
    const int xi = std::min(static_cast<int>(x), w_ - 2), yi = std::min(static_cast<int>(y), h_ - 2);
    const double fx = x - xi, fy = y - yi;
    const float* r0 = &d_[static_cast<std::size_t>(yi) * w_ + xi];
    const float* r1 = r0 + w_;
    return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
  }
  bool inside(double u, double v) const {
    const double x = u - u0_, y = v - v0_;
    return x >= 0.0 && y >= 0.0 && x <= w_ - 1.0 && y <= h_ - 1.0;
  }
  // The box and its distances, row-major (for the vectorised at() in RingProblem::cost_at).
  int u0() const { return u0_; }
  int v0() const { return v0_; }
  int width() const { return w_; }
  int height() const { return h_; }
  const float* data() const { return d_.data(); }

private:
  int u0_, v0_, w_ = 0, h_ = 0;
  std::vector<float> d_;
};

// One ring's model and its start: what a cost evaluation needs, precomputed.
struct RingProblem {
  const Mat34* P = nullptr;
  std::vector<Vec3> local;   // unloaded wire samples (x', y', z'), mm
  double radius0_mm = 1.0, height0_mm = 1.0;
  double max_radius_mm = 1.0;  // the lumen's bound on the deployed radius
  // The lumen's bounds on the proximal and distal rows' radii (each the widest lumen over
  // its half of the ring, with the same slack): used instead of max_radius_mm on the middle
  // radius where `rows_bound` (the coned search, search()). 0 = unknown.
  double max_proximal_mm = 0.0, max_distal_mm = 0.0;
  bool rows_bound = false;
  Vec3 center0 = Vec3::Zero(), axis0 = Vec3::UnitZ(), b1 = Vec3::UnitX(), b2 = Vec3::UnitY();
  Vec3 du_mm = Vec3::Zero(), dv_mm = Vec3::Zero();  // 3D shift per pixel of image motion at the start's depth
  double twist_period = 2.0 * kPi;
  double max_shift_px = 10.0;
  double tau_px = 3.0;

  struct Pose {
    Vec3 c, a, e1, e2;
    double r, h, phi, taper, ex, ey;
  };
  Pose pose(const Params& x) const {
    Pose p;
    p.c = center0 + x[0] * du_mm + x[1] * dv_mm;
    p.a = (axis0 + x[2] * b1 + x[3] * b2).normalized();
    const Vec3 e1 = (b1 - b1.dot(p.a) * p.a).normalized();
    p.e1 = e1;
    p.e2 = p.a.cross(e1);
    p.phi = x[4];
    p.r = radius0_mm * std::exp(x[5]);
    p.h = height0_mm * std::exp(x[6]);
    p.taper = x[7];
    p.ex = x[8];
    p.ey = x[9];
    return p;
  }
  /// Unloaded sample w at pose p, world mm.
  Vec3 point(const Pose& p, const Vec3& w, double cphi, double sphi) const {
    const double sh = p.h / height0_mm;
    double x = cphi * w.x() - sphi * w.y(), y = sphi * w.x() + cphi * w.y();
    const double rho2 = std::max(1e-12, x * x + y * y);
    // A ring pressed into an oval or tapering lumen: radial scale varies with the clock
    // angle (cos 2θ, sin 2θ) and along the axis.
    const double sr = p.r / radius0_mm * (1.0 + p.taper * 2.0 * w.z() / height0_mm) *
                      (1.0 + (p.ex * (x * x - y * y) + p.ey * 2.0 * x * y) / rho2);
    x *= sr;
    y *= sr;
    return p.c + x * p.e1 + y * p.e2 + sh * w.z() * p.a;
  }
  Vec2 sample(const Pose& p, const Vec3& w, double cphi, double sphi) const { return project_px(*P, point(p, w, cphi, sphi)); }
  // Penalty (px²) keeping the parameters physical: deployed radius within [0.55, 1] of the
  // unloaded one and the lumen's bound, height within [0.8, 1.45], shift and tilt bounded.
  double penalty(const Params& x) const {
    double pen = 0.0;
    auto over = [&](double v, double lo, double hi) {
      const double e = v < lo ? lo - v : (v > hi ? v - hi : 0.0);
      pen += 400.0 * e * e;
    };
    const double r = radius0_mm * std::exp(x[5]);
    if (rows_bound) {
      // The rows' radii with the taper (point(): 1 ∓ taper at the proximal, distal apices).
      over(r, 0.55 * radius0_mm, radius0_mm);
      over(r * (1.0 - x[7]), 0.0, max_proximal_mm);
      over(r * (1.0 + x[7]), 0.0, max_distal_mm);
    } else
      over(r, 0.55 * radius0_mm, std::min(radius0_mm, max_radius_mm));
    over(x[6], std::log(0.8), std::log(1.45));
    over(std::hypot(x[0], x[1]) / max_shift_px, 0.0, 1.0);
    over(std::hypot(x[2], x[3]), 0.0, std::tan(25.0 * kPi / 180.0));
    over(x[7], -0.15, 0.15);
    over(std::hypot(x[8], x[9]), 0.0, 0.15);
    return pen;
  }
  /// Sets the model's samples (and what the hot loop needs of each: tx … tb).
  void set_local(std::vector<Vec3> samples) {
    local = std::move(samples);
    for (auto* v : {&tx, &ty, &tz, &ta, &tb}) v->resize(local.size());
    for (std::size_t k = 0; k < local.size(); ++k) {
      const Vec3& w = local[k];
      const double inv_rho2 = 1.0 / std::max(1e-12, w.x() * w.x() + w.y() * w.y());
      tx[k] = w.x();
      ty[k] = w.y();
      tz[k] = w.z();
      ta[k] = (w.x() * w.x() - w.y() * w.y()) * inv_rho2;
      tb[k] = 2.0 * w.x() * w.y() * inv_rho2;
    }
  }
  // The hot loop: sample() folded into one affine map per pose. The twist is taken into the
  // map's columns (the sample's x, y enter unrotated) and the oval's cos 2θ, sin 2θ terms
  // rotate by 2φ, so that per sample there remain the radial scale, one 3-vector
  // combination and the perspective division.
  //
  // With a finite `bound` the evaluation stops once the cost is sure to exceed it and returns
  // +∞: callers that only ask whether the cost is below the bound (Nelder–Mead's reflection,
  // expansion and contraction, the scan's running best) take the same decisions, on a
  // fraction of the samples (checked every 4 samples).
  double cost(const Params& x, const WireDistance& dist, double bound = std::numeric_limits<double>::infinity()) const {
    return cost_at(pose_map(x), penalty(x), dist, bound);
  }
  // The pose folded into the map of a sample's local (x, y, z) to its homogeneous image point
  // P · (c + X e1 + Y e2 + Z a), X, Y the twisted, scaled x, y.
  struct PoseMap {
    Vec3 G0, G1, G2, A3;          // x G0 + y G1 scaled, + z G2 + A3 (A3 = P · c)
    double r_scale, taper, E1, E2;  // radial scale, its change along z, the oval's terms
  };
  /// P · c for the centre c of pose x: the one part of the map a shift of the ring changes.
  Vec3 image_origin(const Params& x) const {
    const Vec3 c = center0 + x[0] * du_mm + x[1] * dv_mm;
    return P->leftCols<3>() * c + P->col(3);
  }
  PoseMap pose_map(const Params& x) const {
    const Pose p = pose(x);
    const Mat3 M = P->leftCols<3>();
    const Vec3 A0 = M * p.e1, A1 = M * p.e2, A2 = M * p.a;
    const double c = std::cos(p.phi), s = std::sin(p.phi);
    PoseMap m;
    m.r_scale = p.r / radius0_mm;
    m.taper = 2.0 * p.taper / height0_mm;
    // Rotated by φ: X = c x − s y, Y = s x + c y, so X A0 + Y A1 = x G0 + y G1.
    m.G0 = c * A0 + s * A1;
    m.G1 = c * A1 - s * A0;
    m.G2 = (p.h / height0_mm) * A2;
    m.A3 = image_origin(x);
    // (X² − Y²)/ρ² = cos 2φ a − sin 2φ b and 2XY/ρ² = sin 2φ a + cos 2φ b (a, b: the unrotated
    // sample's): the oval term ex (…) + ey (…) = E1 a + E2 b.
    const double c2 = c * c - s * s, s2 = 2.0 * s * c;
    m.E1 = p.ex * c2 + p.ey * s2;
    m.E2 = p.ey * c2 - p.ex * s2;
    return m;
  }
  /// cost() of the pose whose map is `m` and penalty `pen`.
  double cost_at(const PoseMap& m, double pen, const WireDistance& dist,
                 double bound = std::numeric_limits<double>::infinity()) const {
    const double n = static_cast<double>(local.size());
    // Sum of squared distances beyond which the cost exceeds the bound (the relative margin
    // keeps the rounding of sum / n + pen from deciding a tie the other way).
    const double limit = (bound - pen) * n * (1.0 + 1e-12) + 1e-300;
#if EVAR_RING_COST_AVX2
    // (EVAR_RING_COST_SCALAR set: the scalar loop everywhere, e.g. to compare the two.)
    static const bool avx2 = __builtin_cpu_supports("avx2") && std::getenv("EVAR_RING_COST_SCALAR") == nullptr;
    if (avx2) {
      bool stopped = false;
      const double sum = squared_distances_avx2(m, dist, limit, &stopped);
      return stopped ? std::numeric_limits<double>::infinity() : sum / n + pen;
    }
#endif
    double sum = 0.0;
    for (std::size_t k = 0; k < tx.size(); ++k) {
      const double d = sample_distance(m, dist, k);
      sum += d * d;
      if ((k & 3u) == 3u && sum > limit) return std::numeric_limits<double>::infinity();
    }
    return sum / n + pen;
  }
  /// Sample k's truncated distance to the wire at the pose mapped by `m`, px.
  double sample_distance(const PoseMap& m, const WireDistance& dist, std::size_t k) const {
    const double sr = m.r_scale * (1.0 + m.taper * tz[k]) * (1.0 + m.E1 * ta[k] + m.E2 * tb[k]);
    const double hx = sr * (tx[k] * m.G0.x() + ty[k] * m.G1.x()) + tz[k] * m.G2.x() + m.A3.x();
    const double hy = sr * (tx[k] * m.G0.y() + ty[k] * m.G1.y()) + tz[k] * m.G2.y() + m.A3.y();
    const double hw = sr * (tx[k] * m.G0.z() + ty[k] * m.G1.z()) + tz[k] * m.G2.z() + m.A3.z();
    const double inv = 1.0 / hw;
    return std::min(dist.at(hx * inv, hy * inv, tau_px), tau_px);
  }
#if EVAR_RING_COST_AVX2
  // The same sum, four samples at a time: the same operations in the same order on each
  // lane (no fused multiply-add), the lanes' squares added one by one in the samples'
  // order — the scalar loop's value bit for bit. Stops (setting `stopped`) where the scalar
  // loop would.
  __attribute__((target("avx2"))) double squared_distances_avx2(const PoseMap& m, const WireDistance& dist, double limit,
                                                                bool* stopped) const {
    const std::size_t n4 = tx.size() / 4 * 4;
    const __m256d one = _mm256_set1_pd(1.0), tau = _mm256_set1_pd(tau_px);
    const __m256d r_scale = _mm256_set1_pd(m.r_scale), taper = _mm256_set1_pd(m.taper);
    const __m256d e1 = _mm256_set1_pd(m.E1), e2 = _mm256_set1_pd(m.E2);
    const __m256d g0[3] = {_mm256_set1_pd(m.G0.x()), _mm256_set1_pd(m.G0.y()), _mm256_set1_pd(m.G0.z())};
    const __m256d g1[3] = {_mm256_set1_pd(m.G1.x()), _mm256_set1_pd(m.G1.y()), _mm256_set1_pd(m.G1.z())};
    const __m256d g2[3] = {_mm256_set1_pd(m.G2.x()), _mm256_set1_pd(m.G2.y()), _mm256_set1_pd(m.G2.z())};
    const __m256d a3[3] = {_mm256_set1_pd(m.A3.x()), _mm256_set1_pd(m.A3.y()), _mm256_set1_pd(m.A3.z())};
    const __m256d u0 = _mm256_set1_pd(dist.u0()), v0 = _mm256_set1_pd(dist.v0()), zero = _mm256_setzero_pd();
    const __m256d umax = _mm256_set1_pd(dist.width() - 1.0), vmax = _mm256_set1_pd(dist.height() - 1.0);
    const __m128i xcap = _mm_set1_epi32(dist.width() - 2), ycap = _mm_set1_epi32(dist.height() - 2);
    const __m128i stride = _mm_set1_epi32(dist.width());
    const float* d = dist.data();
    double sum = 0.0;
    alignas(32) double sq[4];
    for (std::size_t k = 0; k < n4; k += 4) {
      const __m256d x = _mm256_loadu_pd(&tx[k]), y = _mm256_loadu_pd(&ty[k]), z = _mm256_loadu_pd(&tz[k]);
      const __m256d a = _mm256_loadu_pd(&ta[k]), b = _mm256_loadu_pd(&tb[k]);
      const __m256d sr = _mm256_mul_pd(_mm256_mul_pd(r_scale, _mm256_add_pd(one, _mm256_mul_pd(taper, z))),
                                       _mm256_add_pd(_mm256_add_pd(one, _mm256_mul_pd(e1, a)), _mm256_mul_pd(e2, b)));
      __m256d h[3];
      for (int c = 0; c < 3; ++c)
        h[c] = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(sr, _mm256_add_pd(_mm256_mul_pd(x, g0[c]), _mm256_mul_pd(y, g1[c]))),
                                           _mm256_mul_pd(z, g2[c])),
                             a3[c]);
      const __m256d inv = _mm256_div_pd(one, h[2]);
      // WireDistance::at on each lane.
      const __m256d px = _mm256_sub_pd(_mm256_mul_pd(h[0], inv), u0), py = _mm256_sub_pd(_mm256_mul_pd(h[1], inv), v0);
      const __m256d in = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(px, zero, _CMP_GE_OQ), _mm256_cmp_pd(py, zero, _CMP_GE_OQ)),
                                       _mm256_and_pd(_mm256_cmp_pd(px, umax, _CMP_LE_OQ), _mm256_cmp_pd(py, vmax, _CMP_LE_OQ)));
      const __m256d sx = _mm256_and_pd(in, px), sy = _mm256_and_pd(in, py);  // outside lanes read pixel 0
      const __m128i xi = _mm_min_epi32(_mm256_cvttpd_epi32(sx), xcap), yi = _mm_min_epi32(_mm256_cvttpd_epi32(sy), ycap);
      const __m256d fx = _mm256_sub_pd(sx, _mm256_cvtepi32_pd(xi)), fy = _mm256_sub_pd(sy, _mm256_cvtepi32_pd(yi));
      const __m128i at0 = _mm_add_epi32(_mm_mullo_epi32(yi, stride), xi), at1 = _mm_add_epi32(at0, stride);
      const __m256d r00 = _mm256_cvtps_pd(_mm_i32gather_ps(d, at0, 4)), r01 = _mm256_cvtps_pd(_mm_i32gather_ps(d + 1, at0, 4));
      const __m256d r10 = _mm256_cvtps_pd(_mm_i32gather_ps(d, at1, 4)), r11 = _mm256_cvtps_pd(_mm_i32gather_ps(d + 1, at1, 4));
      const __m256d gx = _mm256_sub_pd(one, fx), gy = _mm256_sub_pd(one, fy);
      const __m256d top = _mm256_add_pd(_mm256_mul_pd(gx, r00), _mm256_mul_pd(fx, r01));
      const __m256d bottom = _mm256_add_pd(_mm256_mul_pd(gx, r10), _mm256_mul_pd(fx, r11));
      const __m256d bilinear = _mm256_add_pd(_mm256_mul_pd(gy, top), _mm256_mul_pd(fy, bottom));
      const __m256d at = _mm256_blendv_pd(tau, bilinear, in);  // `far` = τ outside
      const __m256d dd = _mm256_min_pd(tau, at);                // std::min(at, τ)
      _mm256_store_pd(sq, _mm256_mul_pd(dd, dd));
      sum += sq[0];
      sum += sq[1];
      sum += sq[2];
      sum += sq[3];
      if (sum > limit) {
        *stopped = true;
        return sum;
      }
    }
    for (std::size_t k = n4; k < tx.size(); ++k) {
      const double dk = sample_distance(m, dist, k);
      sum += dk * dk;
    }
    return sum;
  }
#endif
  // Per sample of `local`: x, y, z (mm) and the oval's (x² − y²)/ρ², 2xy/ρ² (ρ² = x² + y²).
  std::vector<double> tx, ty, tz, ta, tb;
};

// Nelder–Mead on the kParams parameters from `x0` with initial steps `step`; `evals` at most.
Params nelder_mead(const RingProblem& prob, const WireDistance& dist, const Params& x0, const Params& step, int evals,
                   double* best_cost) {
  std::array<Params, kParams + 1> v;
  std::array<double, kParams + 1> f;
  v[0] = x0;
  for (int i = 0; i < kParams; ++i) {
    v[static_cast<std::size_t>(i + 1)] = x0;
    v[static_cast<std::size_t>(i + 1)][static_cast<std::size_t>(i)] += step[static_cast<std::size_t>(i)];
  }
  for (std::size_t i = 0; i <= kParams; ++i) f[i] = prob.cost(v[i], dist);
  int used = kParams + 1;
  std::array<std::size_t, kParams + 1> order;
  while (used < evals) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    const std::size_t lo = order[0], hi = order[kParams], second = order[kParams - 1];
    if (f[hi] - f[lo] < 1e-4 * (1.0 + f[lo])) break;
    Params centroid{};
    for (std::size_t i = 0; i <= kParams; ++i)
      if (i != hi)
        for (std::size_t k = 0; k < kParams; ++k) centroid[k] += v[i][k] / kParams;
    auto along = [&](double t) {
      Params p;
      for (std::size_t k = 0; k < kParams; ++k) p[k] = centroid[k] + t * (v[hi][k] - centroid[k]);
      return p;
    };
    const Params xr = along(-1.0);
    const double fr = prob.cost(xr, dist, f[hi]);  // compared with f[lo], f[second], f[hi] only
    ++used;
    if (fr < f[lo]) {
      const Params xe = along(-2.0);
      const double fe = prob.cost(xe, dist, fr);  // compared with fr only
      ++used;
      if (fe < fr) { v[hi] = xe; f[hi] = fe; } else { v[hi] = xr; f[hi] = fr; }
    } else if (fr < f[second]) {
      v[hi] = xr;
      f[hi] = fr;
    } else {
      const Params xc = fr < f[hi] ? along(-0.5) : along(0.5);
      const double fc = prob.cost(xc, dist, std::min(fr, f[hi]));  // compared with min(fr, f[hi]) only
      ++used;
      if (fc < std::min(fr, f[hi])) {
        v[hi] = xc;
        f[hi] = fc;
      } else {
        for (std::size_t i = 0; i <= kParams; ++i) {
          if (i == lo) continue;
          for (std::size_t k = 0; k < kParams; ++k) v[i][k] = v[lo][k] + 0.5 * (v[i][k] - v[lo][k]);
          f[i] = prob.cost(v[i], dist);
          ++used;
        }
      }
    }
  }
  const std::size_t best = static_cast<std::size_t>(std::min_element(f.begin(), f.end()) - f.begin());
  *best_cost = f[best];
  return v[best];
}

// Lumen radius of the path at point index i (0 = unknown).
double lumen_at(const ProjectedPath& path, std::size_t i) { return path.radius_mm.empty() ? 0.0 : path.radius_mm[i]; }

// A ring's problem and what is needed to report its pose.
struct RingSetup {
  RingProblem prob;
  Vec2 axis_px = Vec2::UnitY();  // projected start axis
  double r_scale = 0.0;          // log of the start radius / unloaded radius
  double ppm = 1.0;
  Mat3 M_inv = Mat3::Identity();
  Vec3 source = Vec3::Zero();
  Params x{};                    // current best
  std::vector<std::pair<Params, double>> candidates;  // the last search's local optima and costs
  std::array<int, 4> window{};   // image box (u0, v0, u1, v1) the ring can reach
  double widest_lumen_mm = 0.0;  // widest lumen radius over the stent's height at its start (0 = unknown)
  int path = -1;                 // the centerline line it was set up beside
  double cost = std::numeric_limits<double>::infinity();
};

// The problem of stent i from its separation start; "" or why there is none.
// Whether stent i can have a ring model on centerline line `path_index`.
bool has_model(const DetectionContext& ctx, std::size_t i, int path_index) {
  const ExpectedStent& st = ctx.stents[i];
  return ctx.projection.norm() > 0.0 && st.wire_mm.size() >= 8 && st.peaks >= 1 && path_index >= 0 &&
         path_index < static_cast<int>(ctx.paths.size()) &&
         ctx.paths[static_cast<std::size_t>(path_index)].points_mm.size() ==
             ctx.paths[static_cast<std::size_t>(path_index)].points_px.size();
}

// The problem of stent i started at image point `start_px` beside centerline line
// `path_index` (at the depth of the line's point nearest to it in the image, the line's
// direction as axis); `shift_factor` × its height bounds how far the fit may move it.
// "" or why there is no problem.
std::string set_up(const DetectionContext& ctx, std::size_t i, int path_index, const Vec2& start_px, double shift_factor,
                   RingSetup& out) {
  const ExpectedStent& st = ctx.stents[i];
  if (!has_model(ctx, i, path_index)) return "no ring model (device wire, projection or 3D centerline unknown)";
  const ProjectedPath& path = ctx.paths[static_cast<std::size_t>(path_index)];
  std::size_t near = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < path.points_px.size(); ++k) {
    const double d = (path.points_px[k] - start_px).squaredNorm();
    if (d < best) { best = d; near = k; }
  }
  // Axis: the centerline's direction over about the stent's height around that point.
  std::size_t a = near, b = near;
  while (a > 0 && path.arc_mm[near] - path.arc_mm[a] < 0.5 * st.height_mm) --a;
  while (b + 1 < path.points_mm.size() && path.arc_mm[b] - path.arc_mm[near] < 0.5 * st.height_mm) ++b;
  if (a == b) return "no ring model (centerline line too short)";
  RingProblem& prob = out.prob;
  out.path = path_index;
  prob.P = &ctx.projection;
  std::vector<Vec3> samples;
  for (std::size_t k = 0; k < st.wire_mm.size(); k += 2) samples.push_back(st.wire_mm[k]);  // ~1 mm apart
  prob.set_local(std::move(samples));
  prob.radius0_mm = 0.5 * st.diameter_mm;
  prob.height0_mm = st.height_mm;
  const double lumen = lumen_at(path, near);
  // The widest lumen over each half of the ring (the centre's point in both).
  double proximal = 0.0, distal = 0.0;
  for (std::size_t k = a; k <= b; ++k) {
    if (k <= near) proximal = std::max(proximal, lumen_at(path, k));
    if (k >= near) distal = std::max(distal, lumen_at(path, k));
  }
  out.widest_lumen_mm = std::max(proximal, distal);
  // The wall holds the ring (its wire's centre half a wire inside); 5 % slack for the
  // centerline's radius being the inscribed sphere's.
  const auto held_by = [&](double lumen_mm) { return std::max(0.3 * prob.radius0_mm, 1.05 * lumen_mm - 0.5 * ctx.wire_diameter_mm); };
  prob.max_radius_mm = lumen > 0.0 ? held_by(lumen) : prob.radius0_mm;
  if (lumen > 0.0) {
    prob.max_proximal_mm = held_by(proximal);
    prob.max_distal_mm = held_by(distal);
  }
  prob.axis0 = (path.points_mm[b] - path.points_mm[a]).normalized();
  prob.b1 = prob.axis0.unitOrthogonal();
  prob.b2 = prob.axis0.cross(prob.b1);
  double depth = 0.0;
  project_px(ctx.projection, path.points_mm[near], &depth);
  out.M_inv = ctx.projection.leftCols<3>().inverse();
  out.source = -out.M_inv * ctx.projection.col(3);
  prob.center0 = out.source + depth * (out.M_inv * Vec3(start_px.x(), start_px.y(), 1.0));
  prob.du_mm = depth * (out.M_inv * Vec3(1.0, 0.0, 0.0));
  prob.dv_mm = depth * (out.M_inv * Vec3(0.0, 1.0, 0.0));
  out.ppm = 1.0 / prob.du_mm.norm();
  prob.twist_period = 2.0 * kPi / st.peaks;
  prob.max_shift_px = shift_factor * st.height_mm * out.ppm;
  // (Below near_distances' exact range less the bilinear mix's √2: WireDistance.)
  prob.tau_px = std::min(std::max(2.0, 0.6 * out.ppm), kNearDistancePx - 2.0);
  out.r_scale = std::log(std::min(1.0, prob.max_radius_mm / prob.radius0_mm));
  const double reach = std::max(prob.radius0_mm, 0.75 * prob.height0_mm) * out.ppm * 1.4 + prob.max_shift_px + prob.tau_px + 4.0;
  out.window = {static_cast<int>(std::floor(start_px.x() - reach)), static_cast<int>(std::floor(start_px.y() - reach)),
                static_cast<int>(std::ceil(start_px.x() + reach)), static_cast<int>(std::ceil(start_px.y() + reach))};
  const Vec2 ax = project_px(ctx.projection, prob.center0 + prob.axis0) - project_px(ctx.projection, prob.center0);
  out.axis_px = ax.norm() > 1e-9 ? ax.normalized() : Vec2::UnitY();
  return "";
}

// A search whose best descent costs more than this (px², the close-fit bound's default,
// DetectionParams::max_ring_cost_px2) descends from tilted starts too (search).
constexpr double kTiltedStartsAbovePx2 = 0.2;

// Coarse grid (twist over one period × shift along and across the axis × two radii), then
// Nelder–Mead from the four best distinct starts, from `warm` (if finite cost), from the
// mirror of the best tilt and, for a fit still loose, from tilted starts. Updates s.x, s.cost.
void search_once(RingSetup& s, const WireDistance& dist, const Params* warm) {
  const RingProblem& prob = s.prob;
  const double h_px = prob.height0_mm * s.ppm, d_px = 2.0 * prob.radius0_mm * s.ppm;
  const Vec2 n(-s.axis_px.y(), s.axis_px.x());
  struct Start { double cost; Params x; };
  std::vector<Start> starts;
  constexpr int kTwists = 12;
  for (int t = 0; t < kTwists; ++t)
    for (int along = -3; along <= 3; ++along)
      for (int across = -2; across <= 2; ++across)
        for (int rs = 0; rs < 2; ++rs) {
          const Vec2 shift = along * 0.12 * h_px * s.axis_px + across * 0.04 * d_px * n;
          const Params x{shift.x(), shift.y(), 0.0, 0.0, t * prob.twist_period / kTwists, s.r_scale + (rs ? std::log(0.88) : 0.0), 0.0, 0.0, 0.0, 0.0};
          starts.push_back({0.0, x});
        }
  for_each_index(starts.size(), [&](std::size_t k, std::size_t) { starts[k].cost = prob.cost(starts[k].x, dist); });
  // The best starts that differ (twist by a sixth of its period, or position by a fifth of
  // the height): a ring seen from the side has twists that put its front and back wires
  // on one zig-zag, and those must not crowd out the one that covers both.
  std::sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.cost < b.cost; });
  constexpr std::size_t kStarts = 4;
  std::vector<Start> chosen;
  if (warm) chosen.push_back({prob.cost(*warm, dist), *warm});
  for (const Start& c : starts) {
    if (chosen.size() >= kStarts + (warm ? 1 : 0)) break;
    bool distinct = true;
    for (const Start& o : chosen) {
      double dt = std::fmod(std::abs(c.x[4] - o.x[4]), prob.twist_period);
      dt = std::min(dt, prob.twist_period - dt);
      if (dt < prob.twist_period / 6.0 && std::hypot(c.x[0] - o.x[0], c.x[1] - o.x[1]) < 0.2 * h_px) distinct = false;
    }
    if (distinct) chosen.push_back(c);
  }
  const Params step{0.1 * h_px, 0.1 * h_px, 0.08, 0.08, 0.125 * prob.twist_period, 0.05, 0.05, 0.04, 0.04, 0.04};
  s.cost = std::numeric_limits<double>::infinity();
  s.candidates.clear();
  // Descents from several starts, side by side; their optima are taken in the starts' order
  // (the first of equal costs wins), as one after the other would.
  auto descend_all = [&](const std::vector<Params>& from) {
    std::vector<std::pair<Params, double>> found(from.size());
    for_each_index(from.size(), [&](std::size_t k, std::size_t) {
      double c = 0.0;
      Params x = nelder_mead(prob, dist, from[k], step, 400, &c);
      x = nelder_mead(prob, dist, x, step, 250, &c);  // restart: Nelder–Mead stalls on the truncated cost
      found[k] = {x, c};
    });
    for (const auto& [x, c] : found) {
      s.candidates.push_back({x, c});
      if (c < s.cost) { s.cost = c; s.x = x; }
    }
  };
  std::vector<Params> from;
  for (const Start& start : chosen) from.push_back(start.x);
  descend_all(from);
  // One view hardly tells a ring's tilt towards the source from the same tilt away from it
  // (the mirror image in the plane normal to the ray): descend from the mirror of the best.
  const RingProblem::Pose best = prob.pose(s.x);
  const Vec3 ray = (best.c - s.source).normalized();
  Vec3 mirrored = best.a - 2.0 * best.a.dot(ray) * ray;
  if (mirrored.dot(prob.axis0) < 0.0) mirrored = -mirrored;
  if (mirrored.dot(prob.axis0) > 0.5) {
    Params m = s.x;
    m[2] = mirrored.dot(prob.b1) / mirrored.dot(prob.axis0);
    m[3] = mirrored.dot(prob.b2) / mirrored.dot(prob.axis0);
    descend_all({m});
  }
  // A fit still loose after all that: descend from tilted starts too. The coarse grid's
  // axis is the centerline's, and the descents from it stay near it; a ring tilted ~20° off
  // its centerline is then never found (oblique s5 ring 2, where the neck flares into the
  // sac, tilted 18.5°: on its own truth wire alone 8.8 px off at 1.49 px²; with these
  // starts 0.24 px at 0.000 px²). At the start's place and radius: tilts of 12° and 20° in
  // 8 directions × the grid's twists, the two best descended.
  if (s.cost > kTiltedStartsAbovePx2) {
    std::vector<Start> tilted;
    tilted.reserve(2 * 8 * kTwists);
    for (const double deg : {12.0, 20.0}) {
      const double tan_tilt = std::tan(deg * kPi / 180.0);
      for (int d = 0; d < 8; ++d) {
        const double dir = d * kPi / 4.0;
        for (int t = 0; t < kTwists; ++t) {
          const Params x{0.0, 0.0, tan_tilt * std::cos(dir), tan_tilt * std::sin(dir), t * prob.twist_period / kTwists,
                         s.r_scale, 0.0, 0.0, 0.0, 0.0};
          tilted.push_back({0.0, x});
        }
      }
    }
    for_each_index(tilted.size(), [&](std::size_t k, std::size_t) { tilted[k].cost = prob.cost(tilted[k].x, dist); });
    std::partial_sort(tilted.begin(), tilted.begin() + 2, tilted.end(), [](const Start& a, const Start& b) { return a.cost < b.cost; });
    descend_all({tilted[0].x, tilted[1].x});
  }
}

// A fit still loose where the lumen narrows or widens across the ring (a distal ring in
// its neck): searched once more with each row's radius bounded by the lumen over its own
// half of the ring instead of the middle radius by the lumen at the centre, and kept where
// it fits better. The centre's bound holds a coned ring's wide row in (tube s20 ring 7:
// 13.9 mm of lumen at its proximal end, 10.5 at its centre, its truth rows 12.3 and 9.4 mm;
// fitted to its own truth wire alone the model was 3.3 px off at 0.57 px², coned 1.2 px at
// 0.003 px²). Only loose fits: a close fit's radius is already its wire's, and the looser
// bound lets a ring where the lumen widens take part of its neighbour's wire (tube s12
// ring 3, with every fit so bounded: 90 -> 87 % on its own wire, refused). Main rings only
// (fit_rings): the legs' fits only take their wire away from the main body's, and coned they
// took a little more of it (oblique s41: 1.0 -> 1.9 % of a main ring's wire another's).
// The coned search replaces the first where its cost is at most this fraction of the first's:
// a search from other starts lands on the same optimum a few 0.001 px² apart, and such a
// tie must not move a fit (taking every cheaper one, tube s28 ring 3's tie at 0.211 -> 0.209
// px² changed its later refits: measured 3.1 % narrow, where it had been 1.6 %). The real
// gains measured are 23–57 % (tube s40 ring 7, an unseen seed: 0.386 -> 0.299 px², its
// d_p 3.1 % narrow with 3/4, 1.2 % with 4/5).
constexpr double kConedGain = 0.8;

void search(RingSetup& s, const WireDistance& dist, const Params* warm, bool coned) {
  search_once(s, dist, warm);
  const RingProblem& prob = s.prob;
  if (!coned || s.cost <= kTiltedStartsAbovePx2 || prob.max_proximal_mm <= 0.0 || prob.rows_bound) return;
  const double centre_bound_mm = std::min(prob.radius0_mm, prob.max_radius_mm);
  if (std::max(prob.max_proximal_mm, prob.max_distal_mm) < centre_bound_mm + 0.25) return;  // no wider row allowed
  RingSetup cone = s;
  cone.prob.rows_bound = true;
  cone.r_scale = std::log(std::min(1.0, 0.5 * (prob.max_proximal_mm + prob.max_distal_mm) / prob.radius0_mm));
  search_once(cone, dist, &s.x);
  if (cone.cost < kConedGain * s.cost) s = std::move(cone);
}

// The projected model wire at parameters x (curve_of: at a setup's current pose), every sample of the device's wire.
std::vector<Vec2> curve_at(const RingProblem& prob, const Params& x, const ExpectedStent& st) {
  const RingProblem::Pose pose = prob.pose(x);
  const double c = std::cos(pose.phi), sn = std::sin(pose.phi);
  std::vector<Vec2> out;
  out.reserve(st.wire_mm.size());
  for (const Vec3& w : st.wire_mm) out.push_back(prob.sample(pose, w, c, sn));
  return out;
}
std::vector<Vec2> curve_of(const RingSetup& s, const ExpectedStent& st) { return curve_at(s.prob, s.x, st); }

// The wire pixels (u + width·v, sorted) within `reach_px` of the polyline `curve` (closed).
std::vector<int> near_pixels(const WireMap& map, const std::vector<Vec2>& curve, double reach_px) {
  const int r = static_cast<int>(std::ceil(reach_px));
  std::vector<int> out;
  if (curve.empty()) return out;
  // Each pixel once: the discs around consecutive curve points overlap ~10 times over. The
  // marks cover the curve's box only (a few kB: the callers' threads are short-lived, and a
  // full-image buffer per thread would be faulted in anew each time).
  double umin = curve[0].x(), umax = umin, vmin = curve[0].y(), vmax = vmin;
  for (const Vec2& q : curve) {
    umin = std::min(umin, q.x()); umax = std::max(umax, q.x());
    vmin = std::min(vmin, q.y()); vmax = std::max(vmax, q.y());
  }
  const int bu0 = static_cast<int>(std::lround(umin)) - r, bv0 = static_cast<int>(std::lround(vmin)) - r;
  const int bw = static_cast<int>(std::lround(umax)) + r - bu0 + 1, bh = static_cast<int>(std::lround(vmax)) + r - bv0 + 1;
  std::vector<char> seen(static_cast<std::size_t>(bw) * static_cast<std::size_t>(bh), 0);
  for (std::size_t k = 0; k < curve.size(); ++k) {
    const Vec2 a = curve[k], b = curve[(k + 1) % curve.size()];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    for (int t = 0; t <= steps; ++t) {
      const Vec2 q = a + (b - a) * (static_cast<double>(t) / steps);
      const int cu = static_cast<int>(std::lround(q.x())), cv = static_cast<int>(std::lround(q.y()));
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          const int u = cu + du, v = cv + dv;
          if (u < 0 || v < 0 || u >= map.width || v >= map.height) continue;
          if ((Vec2(u, v) - q).squaredNorm() > reach_px * reach_px) continue;
          const int g = u + map.width * v;
          char& mark = seen[static_cast<std::size_t>(u - bu0) + static_cast<std::size_t>(bw) * static_cast<std::size_t>(v - bv0)];
          if (map.wire[static_cast<std::size_t>(g)] && !mark) {
            mark = 1;
            out.push_back(g);
          }
        }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Marks the wire pixels within `reach_px` of the polyline `curve` (closed) in `mask`.
void mark_near(const WireMap& map, const std::vector<Vec2>& curve, double reach_px, std::vector<char>& mask) {
  for (int g : near_pixels(map, curve, reach_px)) mask[static_cast<std::size_t>(g)] = 1;
}

// The rings' wire pixels near their curves, per ring (empty for rings not fitted), and a
// mask that sets (`value` 1) or clears (0) the other rings' ones selected by `use`.
struct NearSets {
  std::vector<std::vector<int>> pixels;
  /// With `before` (made from `before_curves`, the same reach): its sets taken where a curve
  /// has not changed since.
  NearSets(const WireMap& map, const std::vector<std::vector<Vec2>>& curves, double reach_px,
           const NearSets* before = nullptr, const std::vector<std::vector<Vec2>>* before_curves = nullptr)
      : pixels(curves.size()) {
    for_each_index(curves.size(), [&](std::size_t i, std::size_t) {
      if (before && i < before_curves->size() && curves[i] == (*before_curves)[i]) pixels[i] = before->pixels[i];
      else if (!curves[i].empty()) pixels[i] = near_pixels(map, curves[i], reach_px);
    });
  }
  template <class Use>
  void apply(std::vector<char>& mask, std::size_t except, Use&& use, char value) const {
    for (std::size_t j = 0; j < pixels.size(); ++j)
      if (j != except && use(j))
        for (int g : pixels[j]) mask[static_cast<std::size_t>(g)] = value;
  }
};

// Fraction of the free wire (not `taken`) inside the curve's hull (dilated by `reach_px`)
// that lies farther than `reach_px` from the curve: the wire a candidate leaves unexplained
// where it claims to be the ring.
double unexplained_fraction(const WireMap& map, const std::vector<Vec2>& curve, const std::vector<char>& taken,
                            double reach_px) {
  double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
  for (const Vec2& q : curve) {
    umin = std::min(umin, q.x()); umax = std::max(umax, q.x());
    vmin = std::min(vmin, q.y()); vmax = std::max(vmax, q.y());
  }
  const int pad = static_cast<int>(std::ceil(reach_px)) + 2;
  const int u0 = std::max(0, static_cast<int>(std::floor(umin)) - pad), v0 = std::max(0, static_cast<int>(std::floor(vmin)) - pad);
  const int u1 = std::min(map.width - 1, static_cast<int>(std::ceil(umax)) + pad);
  const int v1 = std::min(map.height - 1, static_cast<int>(std::ceil(vmax)) + pad);
  if (u1 <= u0 || v1 <= v0) return 1.0;
  const int w = u1 - u0 + 1, h = v1 - v0 + 1;
  std::vector<cv::Point> pts;
  pts.reserve(curve.size());
  for (const Vec2& q : curve) pts.emplace_back(static_cast<int>(std::lround(q.x())) - u0, static_cast<int>(std::lround(q.y())) - v0);
  cv::Mat line(h, w, CV_8U, cv::Scalar(255));
  cv::polylines(line, pts, true, cv::Scalar(0), 1, cv::LINE_8);
  // (Exact to kNearDistancePx, far past the reach asked about.)
  std::vector<float> d;
  near_distances(w, h, [&](int x, int y) { return line.at<unsigned char>(y, x) == 0; }, d);
  std::vector<cv::Point> hull;
  cv::convexHull(pts, hull);
  cv::Mat inside(h, w, CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(inside, hull, cv::Scalar(255));
  cv::polylines(inside, hull, true, cv::Scalar(255), 2 * static_cast<int>(std::ceil(reach_px)) + 1);
  int explained = 0, left = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t g = static_cast<std::size_t>(u0 + x) + static_cast<std::size_t>(map.width) * (v0 + y);
      if (!map.wire[g] || taken[g] || !inside.at<unsigned char>(y, x)) continue;
      (d[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] <= reach_px ? explained : left) += 1;
    }
  return explained + left > 0 ? static_cast<double>(left) / (explained + left) : 0.0;
}

// Of the setup's local optima (its last search's candidates, at least one), the one that
// scores best by both sides: its chamfer cost on `rest` (the others' wire, `taken`, away)
// plus τ² × the fraction of free wire inside its hull that it leaves unexplained (a ring
// whose front and back sit on one zig-zag leaves the other). Sets s.x; returns its curve.
std::vector<Vec2> choose_candidate(const WireMap& map, const ExpectedStent& st, const WireDistance& rest,
                                   const std::vector<char>& taken, double near_px, RingSetup& s) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<Vec2> curve;
  for (const auto& cand : s.candidates) {
    std::vector<Vec2> c = curve_at(s.prob, cand.first, st);
    const double score = s.prob.cost(cand.first, rest) + s.prob.tau_px * s.prob.tau_px * unexplained_fraction(map, c, taken, near_px + 1.0);
    if (score < best) {
      best = score;
      s.x = cand.first;
      curve = std::move(c);
    }
  }
  return curve;
}

// Where a chain of stents (one branch, proximal -> distal) lies along centerline line
// `path_index`: the device's spacing (ExpectedStent::branch_center_mm, or position_mm)
// slides along the line's 3D arc length in 1 mm steps; each stent there scores the best
// coarse chamfer cost over its twist and a lateral offset (up to `lateral_mm` across the
// line: leg stents sit beside the line in the trunk); the chain's place minimises the sum.
// Stents of one shape share one cost profile. Returns one start per chain stent (empty
// when the line is unusable), and the score margin to the best place at least half a
// spacing away in `ambiguity` (px² summed over the chain).
// `alternatives` (optional) receives the best place first, then, per whole number of
// spacings away (±1, ±2, ...), the best place there, each with its score margin to the best
// (px²) and its starts.
struct ChainPlace {
  double place_mm = 0.0;   // arc length of the chain's first stent on the line
  double margin = 0.0;     // its score minus the best's, px²
  std::vector<Vec2> starts;  // one per chain stent, as scan_chain returns them
  std::vector<Vec2> starts_on_line;  // the same with no lateral offset (where those differ, both are fitted)
};
// Cost profile of one stent shape along a line, and the best lateral offset (px) there
// (on_line_px: the best shift with no lateral offset, the alternative start).
struct ScanProfile { std::vector<float> cost; std::vector<Vec2> lateral_px, on_line_px; };
// Profiles already computed on one state of the wire (the caller clears it when the wire
// taken away changes): the legs' lines are scanned for every assignment of legs to lines
// (assign_leg_lines) and then once more for the first leg's own fit — each (line, stent
// wire) profile is computed once.
struct ScanProfiles {
  struct Entry { int path; double lateral_mm; const ExpectedStent* stent; ScanProfile profile; };
  std::vector<Entry> entries;
  const ScanProfile* find(int path, double lateral_mm, const ExpectedStent& st) const {
    for (const Entry& e : entries)
      if (e.path == path && e.lateral_mm == lateral_mm && e.stent->diameter_mm == st.diameter_mm &&
          e.stent->height_mm == st.height_mm && e.stent->peaks == st.peaks && e.stent->wire_mm == st.wire_mm)
        return &e.profile;
    return nullptr;
  }
};
std::vector<Vec2> scan_chain(const DetectionContext& ctx, const std::vector<int>& chain, int path_index,
                             const WireDistance& dist, double lateral_mm, bool distal_end_free, double* ambiguity,
                             double* best_score = nullptr, std::vector<ChainPlace>* alternatives = nullptr,
                             ScanProfiles* cache = nullptr) {
  *ambiguity = 0.0;
  if (chain.empty() || !has_model(ctx, static_cast<std::size_t>(chain[0]), path_index)) return {};
  const ProjectedPath& path = ctx.paths[static_cast<std::size_t>(path_index)];
  const double s_front = path.arc_mm.front(), s_back = path.arc_mm.back();
  constexpr double kStepMm = 1.0;
  const std::size_t n_s = static_cast<std::size_t>(std::floor((s_back - s_front) / kStepMm)) + 1;
  if (n_s < 2) return {};
  auto offset = [&](int i) {
    return branch_position_mm(ctx.stents[static_cast<std::size_t>(i)]) -
           branch_position_mm(ctx.stents[static_cast<std::size_t>(chain[0])]);
  };
  std::vector<ScanProfile> profiles;
  std::vector<std::size_t> profile_of(chain.size());
  std::vector<std::size_t> shape_key;  // chain index of the stent whose shape each profile is
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const ExpectedStent& st = ctx.stents[static_cast<std::size_t>(chain[k])];
    std::size_t found = profiles.size();
    for (std::size_t q = 0; q < shape_key.size(); ++q) {
      const ExpectedStent& o = ctx.stents[static_cast<std::size_t>(chain[shape_key[q]])];
      if (o.diameter_mm == st.diameter_mm && o.height_mm == st.height_mm && o.peaks == st.peaks &&
          std::abs(o.wire_length_mm - st.wire_length_mm) < 1e-6)
        found = q;
    }
    const ScanProfile* cached = found == profiles.size() && cache ? cache->find(path_index, lateral_mm, st) : nullptr;
    if (cached) {
      profiles.push_back(*cached);
      shape_key.push_back(k);
    } else if (found == profiles.size()) {
      ScanProfile prof;
      prof.cost.assign(n_s, 0.0f);
      prof.lateral_px.assign(n_s, Vec2::Zero());
      prof.on_line_px.assign(n_s, Vec2::Zero());
      for_each_index(n_s, [&](std::size_t j, std::size_t) {
        const Vec2 at = path_point_at(path, s_front + j * kStepMm);
        RingSetup setup;
        if (!set_up(ctx, static_cast<std::size_t>(chain[k]), path_index, at, 0.45, setup).empty()) {
          prof.cost[j] = static_cast<float>(setup.prob.tau_px * setup.prob.tau_px);
          return;
        }
        RingProblem light = setup.prob;
        std::vector<Vec3> coarse;
        for (std::size_t m = 0; m < st.wire_mm.size(); m += 5) coarse.push_back(st.wire_mm[m]);  // 2.5 mm apart
        light.set_local(std::move(coarse));
        const Vec2 n(-setup.axis_px.y(), setup.axis_px.x());
        // lateral_mm < 0: as far as the lumen leaves room beside the ring (a main body
        // across a sac runs beside the centerline, up to 30 px in the phantoms' views).
        const double room_mm = lateral_mm >= 0.0 ? lateral_mm : std::max(0.0, setup.widest_lumen_mm - light.radius0_mm);
        const int lateral_steps = room_mm > 0.0 ? 3 : 1;
        const double lateral_step_px = room_mm > 0.0 ? room_mm * setup.ppm / lateral_steps : 0.0;
        double best = std::numeric_limits<double>::infinity(), best_on_line = best;
        for (int t = 0; t < 8; ++t) {
          // One twist's map; the shifts change only its origin.
          RingProblem::PoseMap map_t = light.pose_map(Params{0.0, 0.0, 0.0, 0.0, t * light.twist_period / 8.0, setup.r_scale, 0.0, 0.0, 0.0, 0.0});
          for (int l = -lateral_steps + 1; l < lateral_steps; ++l)
            for (int across = -1; across <= 1; ++across) {
              const Vec2 shift = (l * lateral_step_px + across * 0.05 * 2.0 * light.radius0_mm * setup.ppm) * n;
              const Params x{shift.x(), shift.y(), 0.0, 0.0, t * light.twist_period / 8.0, setup.r_scale, 0.0, 0.0, 0.0, 0.0};
              map_t.A3 = light.image_origin(x);
              const double c = light.cost_at(map_t, light.penalty(x), dist, l == 0 ? std::max(best, best_on_line) : best);
              if (c < best) {
                best = c;
                prof.lateral_px[j] = shift;
              }
              if (l == 0 && c < best_on_line) {
                best_on_line = c;
                prof.on_line_px[j] = shift;
              }
            }
        }
        prof.cost[j] = static_cast<float>(std::min(best, 9.0));  // a ring that cannot be there costs as one on no wire
      });
      if (cache) cache->entries.push_back({path_index, lateral_mm, &st, prof});
      profiles.push_back(std::move(prof));
      shape_key.push_back(k);
    }
    profile_of[k] = found;
  }
  const double far = 9.0;  // a stent off the line scores as on no wire at all (τ² at τ = 3 px)
  auto cost_at = [&](std::size_t k, double s) -> double {
    const double x = (s - s_front) / kStepMm;
    if (x < 0.0 || x > n_s - 1.0) return far;
    const std::size_t j = std::min(static_cast<std::size_t>(x), n_s - 2);
    const double f = x - j;
    const auto& c = profiles[profile_of[k]].cost;
    return (1.0 - f) * c[j] + f * c[j + 1];
  };
  // Place of the chain's first stent, from fully before the line to fully after.
  const double span = offset(chain.back());
  std::vector<double> places, scores;
  // The device ends there: a ring's place one spacing before the first (and, for a leg,
  // after the last) must be empty — else the chain could sit one ring further along the
  // same wire. Scored as the missing cost of a ring there.
  const double first_gap = chain.size() > 1 ? offset(chain[1]) - offset(chain[0]) : ctx.stents[static_cast<std::size_t>(chain[0])].height_mm;
  const double last_gap = chain.size() > 1 ? offset(chain.back()) - offset(chain[chain.size() - 2]) : first_gap;
  for (double s0 = s_front - span; s0 <= s_back; s0 += 0.5 * kStepMm) {
    double total = (far - cost_at(0, s0 - first_gap));
    if (distal_end_free) total += far - cost_at(chain.size() - 1, s0 + span + last_gap);
    for (std::size_t k = 0; k < chain.size(); ++k) total += cost_at(k, s0 + offset(chain[k]));
    places.push_back(s0);
    scores.push_back(total);
  }
  if (places.empty()) return {};
  const std::size_t best = static_cast<std::size_t>(std::min_element(scores.begin(), scores.end()) - scores.begin());
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) spacing = std::min(spacing, offset(chain[k + 1]) - offset(chain[k]));
  if (!std::isfinite(spacing)) spacing = ctx.stents[static_cast<std::size_t>(chain[0])].height_mm;
  double runner_up = std::numeric_limits<double>::infinity();
  // The alternative that matters is the chain a whole number of spacings away (every stent
  // on its neighbour's wire: the wrong indices); between those, the rings' own fits decide.
  for (std::size_t q = 0; q < places.size(); ++q) {
    const double shifts = (places[q] - places[best]) / spacing;
    if (std::abs(shifts) >= 0.75 && std::abs(shifts - std::round(shifts)) <= 0.25) runner_up = std::min(runner_up, scores[q]);
  }
  *ambiguity = runner_up - scores[best];
  if (best_score) *best_score = scores[best];
  if (alternatives) {
    alternatives->clear();
    std::map<long, ChainPlace> by_shift;
    for (std::size_t q = 0; q < places.size(); ++q) {
      const double shifts = (places[q] - places[best]) / spacing;
      const long m = std::lround(shifts);
      if (m == 0 || std::abs(shifts - static_cast<double>(m)) > 0.25) continue;
      const auto it = by_shift.find(m);
      if (it == by_shift.end() || scores[q] - scores[best] < it->second.margin) by_shift[m] = {places[q], scores[q] - scores[best], {}, {}};
    }
    for (const auto& [m, alt] : by_shift) alternatives->push_back(alt);
  }
  auto starts_at = [&](double place, bool on_line) {
    std::vector<Vec2> starts;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const double s = place + offset(chain[k]);
      const double x = std::clamp((s - s_front) / kStepMm, 0.0, n_s - 1.0);
      const ScanProfile& prof = profiles[profile_of[k]];
      const std::size_t j = static_cast<std::size_t>(std::lround(x));
      starts.push_back(path_point_at(path, s) + (on_line ? prof.on_line_px[j] : prof.lateral_px[j]));
    }
    return starts;
  };
  if (alternatives) {
    alternatives->insert(alternatives->begin(), ChainPlace{places[best], 0.0, {}, {}});  // first: the best
    for (ChainPlace& alt : *alternatives) {
      alt.starts = starts_at(alt.place_mm, false);
      alt.starts_on_line = starts_at(alt.place_mm, true);
    }
  }
  return starts_at(places[best], false);
}

// How many of the chain's expected markers (ExpectedStent::marker_positions_mm) have a
// detected blob within `match_mm` of where they appear with the chain's stents at `starts`
// (on centerline line `path_index`; best over the twist about the line and the clock sense,
// per stent); `expected` receives how many markers the chain has. The radio-opaque markers
// are the device's landmarks: a chain one whole spacing off puts them where there is none.
int marker_support(const DetectionContext& ctx, const std::vector<int>& chain, int path_index,
                   const std::vector<Vec2>& starts, const std::vector<Vec2>& blobs, double match_mm, int* expected) {
  *expected = 0;
  int support = 0;
  for (std::size_t k = 0; k < chain.size() && k < starts.size(); ++k) {
    const std::size_t i = static_cast<std::size_t>(chain[k]);
    const std::vector<Vec3>& local = ctx.stents[i].marker_positions_mm;
    if (local.empty()) continue;
    *expected += static_cast<int>(local.size());
    RingSetup setup;
    if (!set_up(ctx, i, path_index, starts[k], 0.45, setup).empty()) continue;
    const double match_px = match_mm * setup.ppm;
    int best = 0;
    constexpr int kTwists = 72;
    for (int t = 0; t < kTwists; ++t)
      for (const double sense : {1.0, -1.0}) {
        const Params x{0.0, 0.0, 0.0, 0.0, 2.0 * kPi * t / kTwists, setup.r_scale, 0.0, 0.0, 0.0, 0.0};
        const RingProblem::Pose pose = setup.prob.pose(x);
        const double c = std::cos(pose.phi), sn = std::sin(pose.phi);
        int found = 0;
        for (const Vec3& m : local) {
          const Vec2 q = setup.prob.sample(pose, Vec3(m.x(), sense * m.y(), m.z()), c, sn);
          for (const Vec2& b : blobs)
            if ((b - q).norm() <= match_px) {
              ++found;
              break;
            }
        }
        best = std::max(best, found);
      }
    support += best;
  }
  return support;
}

// The centerline line of each leg (`legs`: branch indices): the assignment (one line each)
// whose chains, scanned with up to `lateral_mm` beside the line, score best in sum on
// `rest`. Writes line_of[leg].
void assign_leg_lines(const DetectionContext& ctx, const std::vector<std::size_t>& legs, const WireDistance& rest,
                      double lateral_mm, ScanProfiles& cache, std::vector<int>& line_of) {
  std::vector<std::vector<double>> score(legs.size(), std::vector<double>(ctx.paths.size(), 0.0));
  for (std::size_t l = 0; l < legs.size(); ++l)
    for (std::size_t p = 0; p < ctx.paths.size(); ++p) {
      double amb = 0.0;
      const std::vector<int>& ch = ctx.branches[legs[l]].stents;
      const std::vector<Vec2> st = scan_chain(ctx, ch, static_cast<int>(p), rest, lateral_mm, true, &amb, &score[l][p], nullptr, &cache);
      if (st.empty()) score[l][p] = std::numeric_limits<double>::infinity();
    }
  std::vector<int> perm(ctx.paths.size());
  std::iota(perm.begin(), perm.end(), 0);
  double best_total = std::numeric_limits<double>::infinity();
  do {
    double total = 0.0;
    for (std::size_t l = 0; l < legs.size(); ++l)
      total += l < perm.size() ? score[l][static_cast<std::size_t>(perm[l])] : std::numeric_limits<double>::infinity();
    if (total < best_total) {
      best_total = total;
      for (std::size_t l = 0; l < legs.size() && l < perm.size(); ++l) line_of[legs[l]] = perm[l];
    }
  } while (legs.size() <= perm.size() && std::next_permutation(perm.begin(), perm.end()));
}

// The markers compare a chain's places within this (px², summed over the chain) of the
// wire's best, ambiguous or not: at low dose a chain one spacing proximal of its wire
// scored 0.92 px² better than the right place (low-dose s18: its distal ring's faint wire
// under the legs' gates against its proximal ring on no wire), and on bifurcated-20 s18 the
// right place was 0.52 px² behind two wrong ones 0.35 px² apart; the markers lay on blobs
// at the right places only.
constexpr double kMarkersComparePx2 = 3.0;

// The chain's starts (`starts`, its first stent at arc length `place_mm` of line
// `path_index`) moved `delta_mm` along the line, each by its own stretch of the line.
std::vector<Vec2> starts_moved_along(const DetectionContext& ctx, const std::vector<int>& chain, int path_index,
                                     double place_mm, const std::vector<Vec2>& starts, double delta_mm) {
  const ProjectedPath& path = ctx.paths[static_cast<std::size_t>(path_index)];
  const double first = branch_position_mm(ctx.stents[static_cast<std::size_t>(chain.front())]);
  std::vector<Vec2> out = starts;
  for (std::size_t k = 0; k < chain.size() && k < out.size(); ++k) {
    const double s = place_mm + branch_position_mm(ctx.stents[static_cast<std::size_t>(chain[k])]) - first;
    out[k] += path_point_at(path, s + delta_mm) - path_point_at(path, s);
  }
  return out;
}

// The wire alone may not tell a chain's place from one a whole number of stents away, or
// tell it only narrowly (`places`: scan_chain's best and alternatives); its markers may:
// the place within kMarkersComparePx2 of the best whose predicted markers have blobs, at
// least half of them and 2 more than at any other such place. Its index in `places`, or −1.
// Where that settles nothing, each place is tried again moved along the line by up to
// kMarkerSlideFraction of the chain's smallest spacing (1 mm steps), its best support kept:
// where the wire of the markers' own ring is too faint to hold the chain (low-dose s31: ring
// 0 over a vertebra), the wire's place nearest the right one can lie 1 mm off it, with 1 of
// the ring's 4 markers on a blob there and 4 of 4 moved 1 mm. The chosen place's starts are
// then moved so, unless it is the wire's best (where the markers agree, the wire holds it).
constexpr double kMarkerSlideFraction = 0.3;

// Whether markers settle a place: `best` of `expected` on blobs there, at least half of them
// and 2 more than the `second` best place.
bool markers_settle(int best, int second, int expected) {
  return expected >= 2 && best >= std::max(2, (expected + 1) / 2) && best >= std::max(second, 0) + 2;
}

// Where no place the wire offers has its markers on blobs: every place along the line
// (1 mm steps, the wire's best place's starts moved there) is tried for its markers alone,
// and the one whose predicted markers have blobs — at least half of them and 2 more than at
// any place more than half a spacing from it — is added to `places` (margin unknown: +∞)
// and its index returned; else −1. The wire can prefer a wrong place by more than
// kMarkersComparePx2 (oblique s3 with the limb-sized iliac: the main body's chain best at
// 126–137 mm, over the limb's wire, its 4 markers on blobs at 48 mm only).
int place_by_markers_alone(const DetectionContext& ctx, const BranchContext& branch, int path_index,
                           std::vector<ChainPlace>& places, const std::vector<Vec2>& blobs, double match_mm,
                           double spacing_mm) {
  if (places.empty() || !std::isfinite(spacing_mm)) return -1;
  // Fewer than 2 markers on the branch settle no place (markers_settle): no scan.
  int markers = 0;
  for (const int i : branch.stents) markers += static_cast<int>(ctx.stents[static_cast<std::size_t>(i)].marker_positions_mm.size());
  if (markers < 2) return -1;
  const ProjectedPath& path = ctx.paths[static_cast<std::size_t>(path_index)];
  if (path.arc_mm.empty()) return -1;
  const ChainPlace& from = places.front();
  const double extent_mm = branch_position_mm(ctx.stents[static_cast<std::size_t>(branch.stents.back())]) -
                           branch_position_mm(ctx.stents[static_cast<std::size_t>(branch.stents.front())]);
  std::vector<std::pair<double, int>> support;  // (place, markers on blobs)
  int expected = 0;
  for (double place = path.arc_mm.front(); place + extent_mm <= path.arc_mm.back(); place += 1.0) {
    const std::vector<Vec2> moved = starts_moved_along(ctx, branch.stents, path_index, from.place_mm, from.starts, place - from.place_mm);
    support.emplace_back(place, marker_support(ctx, branch.stents, path_index, moved, blobs, match_mm, &expected));
  }
  if (support.empty()) return -1;
  const auto best = std::max_element(support.begin(), support.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  int second = 0;
  for (const auto& [place, sup] : support)
    if (std::abs(place - best->first) > 0.5 * spacing_mm) second = std::max(second, sup);
  log::debug("ring fit: branch ", branch.id, ": no place the wire offers has its markers; by its markers alone at ",
             fixed(best->first, 1), " mm: ", best->second, " of ", expected, " on blobs (elsewhere at most ", second, ")");
  if (!markers_settle(best->second, second, expected)) return -1;
  ChainPlace c;
  c.place_mm = best->first;
  c.margin = std::numeric_limits<double>::infinity();
  c.starts = starts_moved_along(ctx, branch.stents, path_index, from.place_mm, from.starts, c.place_mm - from.place_mm);
  c.starts_on_line = starts_moved_along(ctx, branch.stents, path_index, from.place_mm, from.starts_on_line, c.place_mm - from.place_mm);
  places.push_back(std::move(c));
  log::debug("ring fit: branch ", branch.id, " placed by its markers alone");
  return static_cast<int>(places.size()) - 1;
}

int place_by_markers(const DetectionContext& ctx, const BranchContext& branch, int path_index,
                     std::vector<ChainPlace>& places, const std::vector<Vec2>& blobs, double match_mm,
                     bool markers_alone) {
  double spacing_mm = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < branch.stents.size(); ++k)
    spacing_mm = std::min(spacing_mm, branch_position_mm(ctx.stents[static_cast<std::size_t>(branch.stents[k])]) -
                                          branch_position_mm(ctx.stents[static_cast<std::size_t>(branch.stents[k - 1])]));
  const int slide_steps = std::isfinite(spacing_mm) ? static_cast<int>(std::floor(kMarkerSlideFraction * spacing_mm)) : 0;
  // First at the places as the wire gives them; moved only where that settles nothing (the
  // moves cost 2 × slide_steps more predictions per place).
  for (const int steps : {0, slide_steps}) {
    int expected = 0, best = -1, second = -1, chosen = -1;
    double chosen_delta = 0.0;
    for (std::size_t q = 0; q < places.size(); ++q) {
      if (places[q].margin >= kMarkersComparePx2) continue;
      int support = -1;
      double delta = 0.0;
      for (int step = 0; step <= 2 * steps; ++step) {
        // 0, +1, −1, +2, −2, ... mm: ties go to the smaller move.
        const double d = (step % 2 == 1 ? 1.0 : -1.0) * ((step + 1) / 2);
        const std::vector<Vec2> moved =
            d == 0.0 ? places[q].starts : starts_moved_along(ctx, branch.stents, path_index, places[q].place_mm, places[q].starts, d);
        const int sup = marker_support(ctx, branch.stents, path_index, moved, blobs, match_mm, &expected);
        if (sup > support) {
          support = sup;
          delta = d;
        }
      }
      log::debug("ring fit: branch ", branch.id, " placed at ", fixed(places[q].place_mm, 1), " mm (",
                 fixed(places[q].margin, 2), " px² worse than the best): ", support, " of ", expected, " markers on blobs",
                 delta != 0.0 ? cat(" moved ", fixed(delta, 0), " mm along the line") : std::string());
      if (support > best) {
        second = best;
        best = support;
        chosen = static_cast<int>(q);
        chosen_delta = delta;
      } else {
        second = std::max(second, support);
      }
    }
    if (!markers_settle(best, second, expected)) {
      if (steps == 0 && slide_steps > 0 && expected >= 2) continue;
      return markers_alone ? place_by_markers_alone(ctx, branch, path_index, places, blobs, match_mm, spacing_mm) : -1;
    }
    log::debug("ring fit: branch ", branch.id, " placed by its markers (", best, " of ", expected, ")");
    // Moved only where the markers overrule the wire's best place: where they agree, the wire
    // holds the chain there.
    if (chosen_delta != 0.0 && chosen != 0) {
      ChainPlace& c = places[static_cast<std::size_t>(chosen)];
      c.starts = starts_moved_along(ctx, branch.stents, path_index, c.place_mm, c.starts, chosen_delta);
      c.starts_on_line = starts_moved_along(ctx, branch.stents, path_index, c.place_mm, c.starts_on_line, chosen_delta);
      c.place_mm += chosen_delta;
    }
    return chosen;
  }
  return -1;
}

// Fills `fit` (fitted) from stent i's setup `s` and its projected model `curve`: the pose,
// and the fractions of the curve on the wire (`all`), on its own wire (`own`: the other
// fitted rings' wire taken away — a ring slid half onto its neighbour's wire is on wire,
// but not on its own) and in the band.
void report_fit(const DetectionContext& ctx, std::size_t i, const RingSetup& s, const std::vector<Vec2>& curve,
                const WireDistance& all, const WireDistance& own, double near_px, RingFit& fit) {
  const RingProblem::Pose pose = s.prob.pose(s.x);
  fit.cost = s.prob.cost(s.x, all);
  fit.center_mm = pose.c;
  fit.axis = pose.a;
  fit.twist_rad = pose.phi;
  fit.radius_mm = pose.r;
  fit.height_mm = pose.h;
  fit.curve_px = curve;
  fit.path = s.path;
  {
    const double c = std::cos(pose.phi), sn = std::sin(pose.phi);
    fit.wire_mm.clear();
    for (const Vec3& w : ctx.stents[i].wire_mm) fit.wire_mm.push_back(s.prob.point(pose, w, c, sn));
    fit.e1 = pose.e1;
    fit.e2 = pose.e2;
    // The markers move with the ring's pose (the same point(): radius, height, taper and oval
    // scale them as they do the wire they are sewn to).
    fit.marker_candidates_px.clear();
    const std::vector<Vec3>& local = ctx.stents[i].marker_positions_mm;
    const int turns = std::max(1, ctx.stents[i].peaks);
    for (int j = 0; j < turns && !local.empty(); ++j)
      for (const double sense : {1.0, -1.0}) {
        const double phi = pose.phi + 2.0 * kPi * j / turns, cj = std::cos(phi), sj = std::sin(phi);
        std::vector<Vec2> set;
        for (const Vec3& m : local) set.push_back(s.prob.sample(pose, Vec3(m.x(), sense * m.y(), m.z()), cj, sj));
        fit.marker_candidates_px.push_back(std::move(set));
      }
  }
  int on = 0, on_own = 0, in = 0;
  for (const Vec2& q : fit.curve_px) {
    if (all.inside(q.x(), q.y())) ++in;
    if (all.at(q.x(), q.y(), 1e9) <= near_px) ++on;
    if (own.at(q.x(), q.y(), 1e9) <= near_px) ++on_own;
  }
  fit.on_wire = static_cast<double>(on) / fit.curve_px.size();
  fit.on_own_wire = static_cast<double>(on_own) / fit.curve_px.size();
  fit.in_view = static_cast<double>(in) / fit.curve_px.size();
  double depth = 0.0;
  fit.center_px = project_px(ctx.projection, pose.c, &depth);
  const Vec2 tip = project_px(ctx.projection, pose.c + pose.a);
  fit.axis_px = (tip - fit.center_px).norm() > 1e-9 ? (tip - fit.center_px).normalized() : Vec2::UnitY();
  fit.px_per_mm = 1.0 / (depth * (s.M_inv * Vec3(1.0, 0.0, 0.0))).norm();  // across the ray at the centre's depth
  fit.sin_tilt = std::abs((pose.c - s.source).normalized().dot(pose.a));
  fit.lumen_radius_mm = s.widest_lumen_mm;
  // How far beside its centerline line the ring was fitted (a start on the line reaches
  // 0.45 × its height by the fit alone; the chain scan's lateral starts go farther).
  fit.reach_from_line_px = 0.45 * ctx.stents[i].height_mm * fit.px_per_mm;
  fit.off_line_px = s.path >= 0 ? distance_to_polyline(fit.center_px, ctx.paths[static_cast<std::size_t>(s.path)].points_px, false)
                                : 0.0;  // no line: not beside one
}

}  // namespace

std::vector<RingFit> fit_rings(const WireMap& map, const DetectionContext& ctx, const std::vector<StentRegion>& start,
                               double near_px, const std::vector<Vec2>& marker_blobs, double marker_match_mm,
                               bool coned_fits, bool markers_alone) {
  const std::size_t n = ctx.stents.size();
  require(start.size() == n, "fit_rings: expected one separation start per stent (", n, "), found ", start.size());
  std::vector<RingFit> fits(n);
  std::vector<RingSetup> setups(n);
  const WireDistance all(map);
  if (ctx.branches.size() == 1) {
    // One branch: the separation's span fit placed the rings.
    for_each_index(n, [&](std::size_t i, std::size_t) {
      fits[i].reason = set_up(ctx, i, start[i].path, start[i].center_px, 0.45, setups[i]);
      fits[i].fitted = fits[i].reason.empty();
      if (fits[i].fitted) search(setups[i], all, nullptr, coned_fits);
    });
  } else {
    // Branches in turn, main first, then the legs with the most stents first: each chain
    // slides along its line on the wire the chains before it leave.
    std::vector<std::size_t> order_b(ctx.branches.size());
    std::iota(order_b.begin(), order_b.end(), 0);
    std::stable_sort(order_b.begin() + 1, order_b.end(), [&](std::size_t a, std::size_t b) {
      return ctx.branches[a].stents.size() > ctx.branches[b].stents.size();
    });
    std::vector<char> taken(map.wire.size(), 0);
    ScanProfiles profiles;  // on the wire `taken` leaves: cleared when it changes
    double main_radius_mm = 0.0;
    for (int i : ctx.branches[0].stents) main_radius_mm = std::max(main_radius_mm, 0.5 * ctx.stents[static_cast<std::size_t>(i)].diameter_mm);
    // The legs' lines: the assignment of lines to legs (one line each) whose chains score
    // best in sum, on the wire the main body leaves (the separation's own choice is not
    // reliable where its template fit was ambiguous).
    std::vector<int> line_of(ctx.branches.size(), -1);
    line_of[0] = start[static_cast<std::size_t>(ctx.branches[0].stents.front())].path;
    for (std::size_t b : order_b) {
      const std::vector<int>& chain = ctx.branches[b].stents;
      if (chain.empty()) continue;
      // The wire left to this branch (before the first chain's, all of it: `all`).
      std::optional<WireDistance> rest_here;
      if (b != order_b.front()) rest_here.emplace(map, &taken);
      const WireDistance& rest = rest_here ? *rest_here : all;
      if (b != order_b.front() && line_of[b] < 0 && order_b.size() > 1 && b == order_b[1])
        // First leg: choose the assignment for all legs now (main body's wire taken away).
        assign_leg_lines(ctx, std::vector<std::size_t>(order_b.begin() + 1, order_b.end()), rest,
                         0.6 * main_radius_mm, profiles, line_of);
      const int path_index = line_of[b] >= 0 ? line_of[b] : start[static_cast<std::size_t>(chain.front())].path;
      double ambiguity = 0.0;
      const double lateral_mm = b == 0 ? -1.0 : 0.6 * main_radius_mm;
      std::vector<ChainPlace> places;
      std::vector<Vec2> starts = scan_chain(ctx, chain, path_index, rest, lateral_mm, b != 0, &ambiguity, nullptr, &places, &profiles);
      log::debug("ring fit: branch ", ctx.branches[b].id, " on centerline line ", path_index, ", place ambiguity ", ambiguity,
                 " px²");
      bool anchored = false;
      std::vector<Vec2> starts_on_line = places.empty() ? std::vector<Vec2>{} : places.front().starts_on_line;
      if (!marker_blobs.empty()) {
        // Ambiguous: the markers settle the place. Not: they may still overrule the wire's
        // choice where it holds it only narrowly.
        const int q = place_by_markers(ctx, ctx.branches[b], path_index, places, marker_blobs, marker_match_mm, markers_alone);
        if (q > 0 && ambiguity >= kAmbiguousPx2)
          log::debug("ring fit: branch ", ctx.branches[b].id, " moved by its markers from the wire's best place");
        if (q >= 0) {
          anchored = true;
          starts = places[static_cast<std::size_t>(q)].starts;
          starts_on_line = places[static_cast<std::size_t>(q)].starts_on_line;
        }
      }
      for_each_index(chain.size(), [&](std::size_t k, std::size_t) {
        const std::size_t i = static_cast<std::size_t>(chain[k]);
        if (starts.empty()) {
          fits[i].reason = "no ring model (device wire, projection or 3D centerline unknown)";
          return;
        }
        fits[i].reason = set_up(ctx, i, path_index, starts[k], 0.45, setups[i]);
        fits[i].fitted = fits[i].reason.empty();
        if (!fits[i].fitted) return;
        const bool coned = coned_fits && ctx.stents[i].branch == 0;  // main rings only (search)
        search(setups[i], rest, nullptr, coned);
        // Started beside the line: also fitted from the line itself, the better fit kept (the
        // scan's coarse lateral choice can take another ring's or the legs' wire).
        if (k < starts_on_line.size() && (starts_on_line[k] - starts[k]).norm() > 2.0) {
          RingSetup on_line;
          if (set_up(ctx, i, path_index, starts_on_line[k], 0.45, on_line).empty()) {
            search(on_line, rest, nullptr, coned);
            if (on_line.cost < setups[i].cost) setups[i] = std::move(on_line);
          }
        }
        if (ambiguity < kAmbiguousPx2 && !anchored)
          fits[i].reason = cat("its branch's place along the centerline is ambiguous (the device's spacing fits as well ",
                               "a whole number of stents away: ", ambiguity, " px² apart)");
      });
      profiles.entries.clear();
      for (int i : chain)
        if (fits[static_cast<std::size_t>(i)].fitted)
          mark_near(map, curve_of(setups[static_cast<std::size_t>(i)], ctx.stents[static_cast<std::size_t>(i)]), 1.5, taken);
    }
  }
  // Second pass: each ring refitted with the wire its neighbours' fits explain taken away
  // (two rings must not share one ring's wire), best-fitting neighbours first.
  std::vector<std::vector<Vec2>> curves(n);
  for (std::size_t i = 0; i < n; ++i)
    if (fits[i].fitted) curves[i] = curve_of(setups[i], ctx.stents[i]);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i)
    if (fits[i].fitted) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return setups[a].cost < setups[b].cost; });
  // (Against the first pass's curves, so that the refits are independent of their order.)
  const std::vector<std::vector<Vec2>> first_curves = curves;
  std::vector<std::vector<char>> scratch(worker_count(order.size()), std::vector<char>(map.wire.size(), 0));
  const NearSets first_near(map, first_curves, near_px);
  std::vector<double> first_cost(n, std::numeric_limits<double>::infinity());  // read while the refits write setups
  for (std::size_t i : order) first_cost[i] = setups[i].cost;
  for_each_index(order.size(), [&](std::size_t k, std::size_t worker) {
    const std::size_t i = order[k];
    if (first_cost[i] <= 0.25) return;  // already on its wire to half a pixel rms
    std::vector<char>& taken = scratch[worker];  // all clear between rings
    const auto better = [&](std::size_t j) { return first_cost[j] < first_cost[i]; };
    first_near.apply(taken, i, better, 1);
    const WireDistance rest(map, &taken, &setups[i].window);
    first_near.apply(taken, i, better, 0);
    RingSetup trial = setups[i];
    const Params warm = trial.x;
    search(trial, rest, &warm, coned_fits && ctx.stents[i].branch == 0);
    // Keep the refit if it explains the wire left to it at least as well as the first fit did.
    if (trial.cost <= setups[i].prob.cost(setups[i].x, rest)) {
      setups[i] = trial;
      curves[i] = curve_of(setups[i], ctx.stents[i]);
    }
  });

  // Choose among each ring's local optima by both sides: its wire on the wire (chamfer, with
  // the others' wire taken away) and the free wire inside it that it leaves unexplained.
  // (The near sets of the curves no refit moved are the first pass's.)
  const NearSets refit_near(map, curves, near_px, &first_near, &first_curves);
  const std::vector<std::vector<Vec2>> refit_curves = curves;
  for_each_index(order.size(), [&](std::size_t k, std::size_t worker) {
    const std::size_t i = order[k];
    RingSetup& s = setups[i];
    if (s.candidates.size() < 2) return;
    std::vector<char>& taken = scratch[worker];
    const auto any = [](std::size_t) { return true; };
    refit_near.apply(taken, i, any, 1);
    const WireDistance rest(map, &taken, &setups[i].window);
    curves[i] = choose_candidate(map, ctx.stents[i], rest, taken, near_px, s);
    refit_near.apply(taken, i, any, 0);
  });

  if (scratch.size() < worker_count(n)) scratch.resize(worker_count(n), std::vector<char>(map.wire.size(), 0));
  const NearSets final_near(map, curves, near_px, &refit_near, &refit_curves);
  for_each_index(n, [&](std::size_t i, std::size_t worker) {
    RingFit& fit = fits[i];
    if (!fit.fitted) return;
    std::vector<char>& taken = scratch[worker];
    const auto any = [](std::size_t) { return true; };
    final_near.apply(taken, i, any, 1);
    const WireDistance own(map, &taken, &setups[i].window);
    final_near.apply(taken, i, any, 0);
    report_fit(ctx, i, setups[i], curves[i], all, own, near_px, fit);
  });
  return fits;
}

RingFit refit_ring_at(const WireMap& map, const DetectionContext& ctx, const std::vector<RingFit>& fits, std::size_t i,
                      int path_index, const Vec3& center_mm, double hold, double near_px, const std::vector<char>& takes_wire,
                      bool faint_wire, bool coned_fits) {
  require(i < fits.size() && fits.size() == ctx.stents.size() && takes_wire.size() == fits.size(), "refit_ring_at: stent ", i,
          " of ", fits.size(), " fits (", takes_wire.size(), " flags) for a device of ", ctx.stents.size(), " stents");
  RingFit fit;
  RingSetup s;
  fit.reason = set_up(ctx, i, path_index, project_px(ctx.projection, center_mm), hold, s);
  if (!fit.reason.empty()) return fit;
  fit.fitted = true;
  std::vector<std::vector<Vec2>> others(fits.size());
  for (std::size_t j = 0; j < fits.size(); ++j)
    if (j != i && fits[j].fitted && takes_wire[j]) others[j] = fits[j].curve_px;
  std::vector<char> taken(map.wire.size(), 0);
  const NearSets near(map, others, near_px);
  near.apply(taken, i, [](std::size_t) { return true; }, 1);
  const WireDistance rest(map, &taken, &s.window, faint_wire), all(map, nullptr, nullptr, faint_wire);
  search(s, rest, nullptr, coned_fits);
  const std::vector<Vec2> curve =
      s.candidates.empty() ? curve_of(s, ctx.stents[i]) : choose_candidate(map, ctx.stents[i], rest, taken, near_px, s);
  report_fit(ctx, i, s, curve, all, rest, near_px, fit);
  return fit;
}

}  // namespace evar::imaging
