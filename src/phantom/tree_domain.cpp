#include "phantom/tree_domain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace evar::phantom {

TreeDomain::TreeDomain(const VesselTree& tree, double reach_mm)
    : tubes_(static_cast<int>(tree.tubes.size())), fillet_(tree.fillet_mm), reach_(reach_mm) {
  require(reach_mm > tree.fillet_mm, "TreeDomain: reach_mm: expected more than the fillet ", tree.fillet_mm,
          " mm, found ", reach_mm);
  caps_.resize(tree.tubes.size());
  for (std::size_t t = 0; t < tree.tubes.size(); ++t) {
    const Tube& tube = tree.tubes[t];
    const auto& P = tube.points_mm;
    require(P.size() >= 2, "TreeDomain: tube ", tube.name, " has fewer than 2 points");
    for (std::size_t i = 0; i + 1 < P.size(); ++i)
      segments_.push_back({P[i], P[i + 1], tube.radius_mm[i], tube.radius_mm[i + 1], static_cast<int>(t)});
    // The same caps as tube_sdf / lumen_surface: the end plane, near that end only.
    if (tube.capped_start)
      caps_[t].push_back({P.front(), (P.front() - P[1]).normalized(), tube.radius_mm.front() + reach_mm + 2.0});
    if (tube.capped_end)
      caps_[t].push_back({P.back(), (P.back() - P[P.size() - 2]).normalized(), tube.radius_mm.back() + reach_mm + 2.0});
  }
  all_.resize(segments_.size());
  for (std::size_t s = 0; s < segments_.size(); ++s) all_[s] = static_cast<int>(s);
  auto [lo, hi] = tree.bounds();
  origin_ = lo - Vec3::Constant(reach_mm + cell_);
  for (int d = 0; d < 3; ++d) n_[d] = static_cast<int>(std::ceil((hi[d] - lo[d] + 2.0 * (reach_mm + cell_)) / cell_)) + 1;
  cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  for (std::size_t s = 0; s < segments_.size(); ++s) {
    const Segment& g = segments_[s];
    const double r = std::max(g.ra, g.rb) + reach_mm;
    const Vec3 a = g.a.cwiseMin(g.b) - Vec3::Constant(r), b = g.a.cwiseMax(g.b) + Vec3::Constant(r);
    std::array<int, 3> i0{}, i1{};
    for (int d = 0; d < 3; ++d) {
      i0[d] = std::clamp(static_cast<int>(std::floor((a[d] - origin_[d]) / cell_)), 0, n_[d] - 1);
      i1[d] = std::clamp(static_cast<int>(std::floor((b[d] - origin_[d]) / cell_)), 0, n_[d] - 1);
    }
    for (int k = i0[2]; k <= i1[2]; ++k)
      for (int j = i0[1]; j <= i1[1]; ++j)
        for (int i = i0[0]; i <= i1[0]; ++i)
          cells_[static_cast<std::size_t>(i) + static_cast<std::size_t>(n_[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_[1]) * k)]
              .push_back(static_cast<int>(s));
  }
  prune_cells();
}

double TreeDomain::capsule_value(const Segment& g, const Vec3& x) {
  const Vec3 ab = g.b - g.a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - g.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (x - (g.a + t * ab)).norm() - ((1.0 - t) * g.ra + t * g.rb);
}

void TreeDomain::prune_cells() {
  // Within a cell, a segment can only be its tube's nearest capsule somewhere in the cell if
  // its lowest possible value there is not above another segment's highest. A capsule value
  // f(x) = |x − c(t(x))| − r(t(x)) is Lipschitz with constant 1 + |rb − ra| / |ab| (distance
  // to the segment: 1; the radius through t(x): |rb − ra| / |ab|), so over the cell it lies
  // within f(centre) ± h·k, h the half-diagonal. Dropping the others changes no result (the
  // minimiser at any point of the cell is kept, ties included), and cuts the sac's cells
  // from every sac segment to the few facing them.
  const double h = 0.5 * std::sqrt(3.0) * cell_;
  std::vector<double> lower, upper_min(static_cast<std::size_t>(tubes_));
  for (int k = 0; k < n_[2]; ++k)
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i) {
        std::vector<int>& list = cells_[static_cast<std::size_t>(i) + static_cast<std::size_t>(n_[0]) *
                                            (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_[1]) * k)];
        if (list.size() < 2) continue;
        const Vec3 centre = origin_ + cell_ * Vec3(i + 0.5, j + 0.5, k + 0.5);
        std::fill(upper_min.begin(), upper_min.end(), std::numeric_limits<double>::infinity());
        lower.resize(list.size());
        for (std::size_t c = 0; c < list.size(); ++c) {
          const Segment& g = segments_[static_cast<std::size_t>(list[c])];
          const double len = (g.b - g.a).norm();
          const double slope = len > 0.0 ? 1.0 + std::abs(g.rb - g.ra) / len : 1.0;
          const double f = capsule_value(g, centre);
          lower[c] = f - h * slope;
          double& u = upper_min[static_cast<std::size_t>(g.tube)];
          u = std::min(u, f + h * slope);
        }
        std::size_t kept = 0;
        for (std::size_t c = 0; c < list.size(); ++c) {
          const int tube = segments_[static_cast<std::size_t>(list[c])].tube;
          // 1e-9 mm: round-off in the bounds must never drop the minimiser.
          if (lower[c] <= upper_min[static_cast<std::size_t>(tube)] + 1e-9) list[kept++] = list[c];
        }
        list.resize(kept);
        list.shrink_to_fit();
      }
}

int TreeDomain::cell_index(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int d = 0; d < 3; ++d) {
    c[d] = static_cast<int>(std::floor((x[d] - origin_[d]) / cell_));
    if (c[d] < 0 || c[d] >= n_[d]) return -1;
  }
  return c[0] + n_[0] * (c[1] + n_[1] * c[2]);
}

geometry::DistanceSample TreeDomain::evaluate(const Vec3& x, bool derivatives) const {
  const int cell = cell_index(x);
  if (cell >= 0) {
    geometry::DistanceSample near = evaluate_over(x, derivatives, cells_[static_cast<std::size_t>(cell)]);
    if (near.phi_mm < reach_) return near;
  }
  // Farther than reach_ outside (rare: an escaping node): every segment, so that phi keeps
  // growing with the distance and its gradient keeps pointing away from the lumen.
  return evaluate_over(x, derivatives, all_);
}

geometry::DistanceSample TreeDomain::evaluate_over(const Vec3& x, bool derivatives, const std::vector<int>& candidates) const {
  geometry::DistanceSample out;
  out.phi_mm = std::numeric_limits<double>::infinity();
  // Per tube: the nearest capsule (value, gradient, curvature).
  constexpr double inf = std::numeric_limits<double>::infinity();
  struct Best {
    double f = inf;
    Vec3 g = Vec3::Zero();
    Mat3 H = Mat3::Zero();
  };
  // Per-tube scratch without a heap allocation per query (trees have 6 tubes).
  constexpr int kStackTubes = 8;
  std::array<Best, kStackTubes> stack_best;
  std::vector<Best> heap_best;
  if (tubes_ > kStackTubes) heap_best.resize(static_cast<std::size_t>(tubes_));
  Best* best = tubes_ > kStackTubes ? heap_best.data() : stack_best.data();
  for (int s : candidates) {
    const Segment& g = segments_[static_cast<std::size_t>(s)];
    const Vec3 ab = g.b - g.a;
    const double len2 = ab.squaredNorm();
    const double t_raw = len2 > 0.0 ? (x - g.a).dot(ab) / len2 : 0.0;
    const double t = std::clamp(t_raw, 0.0, 1.0);
    const Vec3 d = x - (g.a + t * ab);
    const double dist = d.norm();
    const double f = dist - ((1.0 - t) * g.ra + t * g.rb);
    Best& b = best[g.tube];
    if (f >= b.f) continue;
    b.f = f;
    if (!derivatives) continue;
    const Vec3 n = dist > 1e-12 ? Vec3(d / dist) : Vec3::UnitX();
    const bool interior = t_raw > 0.0 && t_raw < 1.0;
    // On the cylinder part the radius varies with t(x): ∇r = (rb − ra) ab / |ab|².
    b.g = interior ? Vec3(n - (g.rb - g.ra) / len2 * ab) : n;
    if (dist > 1e-9) {
      Mat3 P = Mat3::Identity() - n * n.transpose();
      if (interior) {
        const Vec3 e = ab / std::sqrt(len2);
        P -= e * e.transpose();
      }
      b.H = P / dist;
    } else {
      b.H.setZero();
    }
  }
  bool any = false;
  double f = inf;
  Vec3 grad = Vec3::Zero();
  Mat3 hess = Mat3::Zero();
  for (int t = 0; t < tubes_; ++t) {
    Best b = best[t];
    if (!(b.f < inf)) continue;
    for (const Cap& c : caps_[static_cast<std::size_t>(t)]) {
      if ((x - c.point).norm() > c.reach) continue;
      const double plane = (x - c.point).dot(c.normal);
      if (plane > b.f) b = {plane, c.normal, Mat3::Zero()};
    }
    if (!any) {
      f = b.f, grad = b.g, hess = b.H;
      any = true;
      continue;
    }
    // Smooth union (anatomy.hpp smooth_min): weights (1 − w, w) on the two gradients.
    const double diff = std::abs(f - b.f);
    const bool first_smaller = f < b.f;
    const double lo = first_smaller ? f : b.f;
    if (diff >= fillet_) {
      if (!first_smaller) f = b.f, grad = b.g, hess = b.H;
      continue;
    }
    const double h = (fillet_ - diff) / fillet_;
    const double w = 0.5 * h;  // weight of the larger of the two
    const Vec3 g_small = first_smaller ? grad : b.g, g_large = first_smaller ? b.g : grad;
    const Mat3 H_small = first_smaller ? hess : b.H, H_large = first_smaller ? b.H : hess;
    f = lo - h * h * fillet_ * 0.25;
    grad = (1.0 - w) * g_small + w * g_large;
    hess = (1.0 - w) * H_small + w * H_large;
  }
  if (!any) return out;
  out.phi_mm = f;
  out.gradient = grad;
  out.hessian = hess;
  return out;
}

double TreeDomain::value(const Vec3& x_mm) const { return evaluate(x_mm, false).phi_mm; }

geometry::DistanceSample TreeDomain::sample(const Vec3& x_mm) const { return evaluate(x_mm, true); }

}  // namespace evar::phantom
