#pragma once
// Closed polylines (2D or 3D points with Eigen vector arithmetic).
#include <vector>

namespace evar {

/// Length-weighted centroid of the closed polyline through `loop` (each segment's midpoint
/// weighted by its length): the barycenter of a wire drawn along it, independent of how it
/// is sampled. `fallback` for a loop of zero length (or fewer than 2 points).
template <class V>
V loop_length_centroid(const std::vector<V>& loop, const V& fallback) {
  V sum = V::Zero();
  double length = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const V& a = loop[k];
    const V& b = loop[(k + 1) % loop.size()];
    const double l = (b - a).norm();
    sum += 0.5 * l * (a + b);
    length += l;
  }
  return length > 0.0 ? V(sum / length) : fallback;
}

}  // namespace evar
