#include "phantom/truth.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/polyline.hpp"

namespace evar::phantom {

std::vector<Vec3> sample_ring(const WireRing& ring, double max_spacing_mm) {
  const std::size_t n = ring.nodes_mm.size();
  require(n >= 3 && ring.tangents.size() == n, "truth: wire ring: expected >= 3 nodes with tangents, found ", n,
          " nodes and ", ring.tangents.size(), " tangents");
  require_positive(max_spacing_mm, "truth: max_spacing_mm");
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p0 = ring.nodes_mm[i];
    const Vec3& p1 = ring.nodes_mm[(i + 1) % n];
    const double L = (p1 - p0).norm();
    const Vec3 m0 = L * ring.tangents[i], m1 = L * ring.tangents[(i + 1) % n];
    // The Hermite arc is at most a few % longer than its chord here (nodes ≤ 1 mm apart,
    // turns ≤ 0.25 rad per element): 10 % headroom keeps the spacing bound.
    const int pieces = std::max(1, static_cast<int>(std::ceil(1.1 * L / max_spacing_mm)));
    for (int k = 0; k < pieces; ++k) {
      const double t = static_cast<double>(k) / pieces, t2 = t * t, t3 = t2 * t;
      out.push_back((2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1);
    }
  }
  return out;
}

Vec3 ring_barycenter(const std::vector<Vec3>& p) {
  require(p.size() >= 2, "truth: barycenter of fewer than 2 points");
  const Vec3 nan = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  const Vec3 c = loop_length_centroid(p, nan);
  require(c.allFinite(), "truth: barycenter of a ring of zero length");
  return c;
}

Vec3 stent_axis(const WireRing& ring, const std::vector<int>& proximal_tips, const std::vector<int>& distal_tips) {
  require(!proximal_tips.empty() && !distal_tips.empty(), "truth: stent axis needs proximal and distal apex tips");
  Vec3 p = Vec3::Zero(), d = Vec3::Zero();
  for (int i : proximal_tips) p += ring.nodes_mm.at(static_cast<std::size_t>(i));
  for (int i : distal_tips) d += ring.nodes_mm.at(static_cast<std::size_t>(i));
  const Vec3 axis = d / static_cast<double>(distal_tips.size()) - p / static_cast<double>(proximal_tips.size());
  require(axis.norm() > 1e-9, "truth: proximal and distal apices coincide: no stent axis");
  return axis.normalized();
}

Vec3 carry_point(const Vec3& x, const std::vector<Vec3>& rest, const std::vector<Vec3>& deployed) {
  require(rest.size() == deployed.size() && rest.size() >= 3, "truth: carry_point: expected matching node lists (>= 3)");
  const std::size_t n = rest.size();
  double wsum = 0.0;
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  std::vector<double> w(n);
  for (std::size_t j = 0; j < n; ++j) {
    w[j] = 1.0 / ((rest[j] - x).squaredNorm() + 1.0);
    wsum += w[j];
    ca += w[j] * rest[j];
    cb += w[j] * deployed[j];
  }
  ca /= wsum;
  cb /= wsum;
  Mat3 H = Mat3::Zero();
  for (std::size_t j = 0; j < n; ++j) H += w[j] * (rest[j] - ca) * (deployed[j] - cb).transpose();
  const Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Mat3 R = svd.matrixV() * D * svd.matrixU().transpose();
  return cb + R * (x - ca);
}

}  // namespace evar::phantom
