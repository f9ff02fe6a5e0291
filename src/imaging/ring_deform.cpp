#include "imaging/ring_deform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "core/polyline.hpp"
#include "imaging/cell_grid.hpp"

namespace evar::imaging {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

double wrap_positive(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

// d(pixel)/d(world) at X: rows (a − u c)/h, (b − v c)/h for P's rows a, b, c and h = c·X + c0.
Eigen::Matrix<double, 2, 3> projection_jacobian(const Mat34& P, const Vec3& X) {
  const Vec3 x = P.leftCols<3>() * X + P.col(3);
  const double h = x.z(), u = x.x() / h, v = x.y() / h;
  Eigen::Matrix<double, 2, 3> J;
  J.row(0) = (P.block<1, 3>(0, 0) - u * P.block<1, 3>(2, 0)) / h;
  J.row(1) = (P.block<1, 3>(1, 0) - v * P.block<1, 3>(2, 0)) / h;
  return J;
}

}  // namespace

DeformedRing deform_ring(const RingFit& ring, const Mat34& P, const std::vector<Vec2>& wire_px,
                         const DeformParams& params) {
  DeformedRing out;
  const std::size_t n = ring.wire_mm.size();
  out.wire_mm = ring.wire_mm;
  out.curve_px.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.curve_px[k] = project_px(P, ring.wire_mm[k]);
  out.centroid_px = loop_length_centroid(out.curve_px, Vec2(Vec2::Zero()));
  if (n < 8 || wire_px.empty()) return out;

  // Axial coordinate and clock angle of each sample.
  std::vector<double> z(n), theta(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 d = ring.wire_mm[k] - ring.center_mm;
    z[k] = d.dot(ring.axis);
    theta[k] = wrap_positive(std::atan2(d.dot(ring.e2), d.dot(ring.e1)));
  }
  // Apices: extrema of z along the wire over ±n/(8·peaks) samples (a flat apex once).
  int extrema = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double zp = z[(k + n - 1) % n], zn = z[(k + 1) % n];
    extrema += (z[k] > zp && z[k] >= zn) || (z[k] < zp && z[k] <= zn);
  }
  const std::size_t half = std::max<std::size_t>(1, n / static_cast<std::size_t>(std::max(8, 4 * std::max(1, extrema))));
  std::vector<std::size_t> apex;
  std::vector<int> row;  // +1 distal apex, −1 proximal apex, 2 + p the p-th point along a strut
  for (std::size_t k = 0; k < n; ++k) {
    bool is_max = true, is_min = true;
    for (std::size_t d = 1; d <= half; ++d) {
      const double a = z[(k + n - d) % n], b = z[(k + d) % n];
      is_max = is_max && z[k] > a && z[k] >= b;
      is_min = is_min && z[k] < a && z[k] <= b;
    }
    if (is_max || is_min) {
      apex.push_back(k);
      row.push_back(is_max ? 1 : -1);
    }
  }
  // And the middle of each strut (halfway along the wire between two apices): the struts
  // bend as well (row 0).
  if (params.strut_points > 0 && apex.size() >= 2) {
    const std::size_t na = apex.size();
    for (std::size_t j = 0; j < na; ++j) {
      const std::size_t a = apex[j], b = apex[(j + 1) % na];
      const std::size_t len = (b + n - a) % n;
      for (int p = 1; p <= params.strut_points; ++p) {
        apex.push_back((a + len * static_cast<std::size_t>(p) / static_cast<std::size_t>(params.strut_points + 1)) % n);
        row.push_back(2 + p);  // its own row: the same place on every strut
      }
    }
  }
  const std::size_t m = apex.size();
  out.apices = static_cast<int>(m);
  if (m < 4) return out;
  std::vector<std::size_t> order(m);
  for (std::size_t j = 0; j < m; ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return theta[apex[a]] < theta[apex[b]]; });
  std::vector<double> apex_theta(m);
  std::vector<int> apex_row(m);
  for (std::size_t j = 0; j < m; ++j) {
    apex_theta[j] = theta[apex[order[j]]];
    apex_row[j] = row[order[j]];
  }
  // Each sample between two apices by clock angle (cyclic), with the weight of the later.
  std::vector<std::size_t> lo(n);
  std::vector<double> frac(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t j = static_cast<std::size_t>(std::upper_bound(apex_theta.begin(), apex_theta.end(), theta[k]) - apex_theta.begin());
    j = (j + m - 1) % m;
    const double span = wrap_positive(apex_theta[(j + 1) % m] - apex_theta[j]);
    lo[k] = j;
    frac[k] = span > 1e-9 ? std::clamp(wrap_positive(theta[k] - apex_theta[j]) / span, 0.0, 1.0) : 0.0;
  }
  // Same-row neighbours by clock angle (the next apex of that row).
  std::vector<std::size_t> next_same(m);
  for (std::size_t j = 0; j < m; ++j) {
    next_same[j] = j;
    for (std::size_t s = 1; s < m; ++s)
      if (apex_row[(j + s) % m] == apex_row[j]) {
        next_same[j] = (j + s) % m;
        break;
      }
  }

  const Eigen::Index np = static_cast<Eigen::Index>(3 * m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(np);
  const double lambda_prior = 1.0 / (static_cast<double>(m) * params.prior_mm * params.prior_mm);
  const double lambda_row = 1.0 / (static_cast<double>(m) * params.row_mm * params.row_mm);
  std::vector<Vec3> X(n);
  std::vector<Vec2> x(n);
  std::vector<Eigen::Matrix<double, 2, 3>> J(n);
  auto place = [&]() {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = lo[k], b = (lo[k] + 1) % m;
      const Vec3 d = (1.0 - frac[k]) * q.segment<3>(static_cast<Eigen::Index>(3 * a)) +
                     frac[k] * q.segment<3>(static_cast<Eigen::Index>(3 * b));
      X[k] = ring.wire_mm[k] + d;
      x[k] = project_px(P, X[k]);
      J[k] = projection_jacobian(P, X[k]);
    }
  };
  // Adds w·|e + G δ|² for a residual e whose Jacobian in the displacements of the two apices
  // around sample k is G = scale·[(1 − f)·J | f·J] (J: the sample's projection Jacobian, f
  // its blend): J^T J and J^T e once, each block a multiple of them.
  Eigen::MatrixXd A(np, np);
  Eigen::VectorXd g(np);
  auto add = [&](const Vec2& e, std::size_t k, double scale, double w) {
    const Eigen::Matrix3d jtj = J[k].transpose() * J[k];
    const Vec3 jte = J[k].transpose() * e;
    const double alpha = scale * (1.0 - frac[k]), beta = scale * frac[k];
    const Eigen::Index ia = static_cast<Eigen::Index>(3 * lo[k]), ib = static_cast<Eigen::Index>(3 * ((lo[k] + 1) % m));
    A.block<3, 3>(ia, ia) += (w * alpha * alpha) * jtj;
    A.block<3, 3>(ib, ib) += (w * beta * beta) * jtj;
    A.block<3, 3>(ia, ib) += (w * alpha * beta) * jtj;
    A.block<3, 3>(ib, ia) += (w * alpha * beta) * jtj;
    g.segment<3>(ia) += (w * alpha) * jte;
    g.segment<3>(ib) += (w * beta) * jte;
  };
  double fwd2 = 0.0, rev2 = 0.0;
  int nf = 0, nr = 0;
  // The matches' grids: the wire once; the model's segments each pass. Cells of 3 px, over
  // the wire's box widened by the farthest reach (a segment beyond it matches no pixel).
  Vec2 wire_lo = wire_px.front(), wire_hi = wire_px.front();
  for (const Vec2& w : wire_px) {
    wire_lo = wire_lo.cwiseMin(w);
    wire_hi = wire_hi.cwiseMax(w);
  }
  const double widest_reach = std::max(params.match_px, params.first_match_px);
  CellGrid wire_grid, segment_grid;
  wire_grid.reset(wire_lo, wire_hi, 3.0);
  wire_grid.build(wire_px.size(), [&](std::size_t i, Vec2& a, Vec2& b) { a = b = wire_px[i]; });
  segment_grid.reset(wire_lo - Vec2(widest_reach, widest_reach), wire_hi + Vec2(widest_reach, widest_reach), 3.0);
  struct Rev { std::size_t k; double t; Vec2 w; };
  std::vector<std::pair<std::size_t, Vec2>> forward;
  std::vector<Rev> reverse;
  forward.reserve(n);
  reverse.reserve(wire_px.size());
  for (int it = 0; it <= params.iterations; ++it) {
    // Coarse to fine: wire the rigid model misses by more than match_px is reached first.
    const double reach = std::max(params.match_px, params.first_match_px - it * (params.first_match_px - params.match_px) / std::max(1, params.iterations / 2));
    const double match2 = reach * reach;
    place();
    A.setZero();
    g.setZero();
    fwd2 = rev2 = 0.0;
    nf = nr = 0;
    // Forward: each sample to its nearest wire pixel (ties: the first pixel, as a scan in
    // order would give).
    forward.clear();
    for (std::size_t k = 0; k < n; ++k) {
      double best = match2;
      std::size_t hit = wire_px.size();
      wire_grid.visit_outward(x[k], reach, [&](std::size_t i) {
        const double d2 = (wire_px[i] - x[k]).squaredNorm();
        if (d2 < best || (d2 == best && i < hit)) { best = d2; hit = i; }
        return std::sqrt(best);
      });
      if (hit < wire_px.size() && best < match2) forward.emplace_back(k, wire_px[hit]);
    }
    // Reverse: each wire pixel to its nearest point of the model polyline (ties: the first
    // segment).
    segment_grid.build(n, [&](std::size_t k, Vec2& a, Vec2& b) {
      a = x[k].cwiseMin(x[(k + 1) % n]);
      b = x[k].cwiseMax(x[(k + 1) % n]);
    });
    reverse.clear();
    for (const Vec2& w : wire_px) {
      double best = match2, bt = 0.0;
      std::size_t bk = n;
      segment_grid.visit_outward(w, reach, [&](std::size_t k) {
        const Vec2& a = x[k];
        const Vec2 ab = x[(k + 1) % n] - a;
        const double l2 = ab.squaredNorm();
        const double t = l2 > 0.0 ? std::clamp((w - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
        const double d2 = (a + t * ab - w).squaredNorm();
        if (d2 < best || (d2 == best && k < bk)) { best = d2; bk = k; bt = t; }
        return std::sqrt(best);
      });
      if (bk < n && best < match2) reverse.push_back({bk, bt, w});
    }
    const double wf = forward.empty() ? 0.0 : 1.0 / static_cast<double>(forward.size());
    const double wr = reverse.empty() ? 0.0 : 1.0 / static_cast<double>(reverse.size());
    for (const auto& [k, p] : forward) {
      const Vec2 e = x[k] - p;
      fwd2 += e.squaredNorm();
      ++nf;
      add(e, k, 1.0, wf);
    }
    for (const Rev& r : reverse) {
      const std::size_t k1 = (r.k + 1) % n;
      const Vec2 e = (1.0 - r.t) * x[r.k] + r.t * x[k1] - r.w;
      rev2 += e.squaredNorm();
      ++nr;
      // The segment's point moves with both its ends' samples (each with its two apices).
      add(e, r.k, 1.0 - r.t, wr);
      add(e, k1, r.t, wr);
    }
    if (it == params.iterations) break;  // the last pass only measures
    // Priors: each apex near the rigid pose, and near its same-row neighbour.
    for (std::size_t j = 0; j < m; ++j) {
      const Eigen::Index ij = static_cast<Eigen::Index>(3 * j), in = static_cast<Eigen::Index>(3 * next_same[j]);
      A.block<3, 3>(ij, ij) += lambda_prior * Eigen::Matrix3d::Identity();
      g.segment<3>(ij) += lambda_prior * q.segment<3>(ij);
      if (in != ij) {
        const Vec3 diff = q.segment<3>(ij) - q.segment<3>(in);
        A.block<3, 3>(ij, ij) += lambda_row * Eigen::Matrix3d::Identity();
        A.block<3, 3>(in, in) += lambda_row * Eigen::Matrix3d::Identity();
        A.block<3, 3>(ij, in) -= lambda_row * Eigen::Matrix3d::Identity();
        A.block<3, 3>(in, ij) -= lambda_row * Eigen::Matrix3d::Identity();
        g.segment<3>(ij) += lambda_row * diff;
        g.segment<3>(in) -= lambda_row * diff;
      }
    }
    // Depth is nearly invisible in one view: the priors hold it; a small ridge keeps the
    // system regular.
    A.diagonal().array() += 1e-9;
    const Eigen::VectorXd step = A.ldlt().solve(-g);
    if (!step.allFinite()) break;
    q += step;
    if (step.norm() < 1e-4) {
      place();
      break;
    }
  }
  out.deformed = true;
  out.wire_mm = X;
  out.curve_px = x;
  out.centroid_px = loop_length_centroid(x, Vec2(Vec2::Zero()));
  out.forward_rms_px = nf ? std::sqrt(fwd2 / nf) : 0.0;
  out.reverse_rms_px = nr ? std::sqrt(rev2 / nr) : 0.0;
  return out;
}

}  // namespace evar::imaging
