#pragma once
// Euclidean distance to the nearest wire pixel, exact up to kNearDistancePx (the ring fit's
// chamfer truncates at a few px): per row the distance along the row, then down the columns
// the minimum of dy² + that over the rows within kNearDistancePx — O(pixels × kNearDistancePx)
// with no queue, against the whole-image exact transform it replaces (OpenCV's
// DIST_MASK_PRECISE), whose values it reproduces bit for bit where they are <= the bound.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace evar::imaging {

/// Distances above this (px) are stored as this.
constexpr int kNearDistancePx = 12;

/// The distances OpenCV's exact transform (cv::DIST_MASK_PRECISE) gives a pixel at squared
/// distance n from the nearest zero pixel, n = 0 … max_n integer: sqrt(n) as that transform
/// rounds it (the ring fit's and the ring assignment's distances were that transform's).
std::vector<float> exact_distance_values(int max_n);

/// exact_distance_values up to kNearDistancePx², computed once.
const std::vector<float>& near_distance_values();

/// Distance (px) from every pixel of a w × h grid to the nearest pixel where `is_wire(x, y)`,
/// exact where <= kNearDistancePx, kNearDistancePx beyond; written to `out` (row-major).
template <class IsWire>
void near_distances(int w, int h, IsWire&& is_wire, std::vector<float>& out) {
  constexpr int kFar = kNearDistancePx + 1;  // "farther than the bound" along a row
  // Squared distances are small integers, exact in float (whose min vectorises on SSE2).
  std::vector<float> row_sq(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::vector<char> row_has_wire(static_cast<std::size_t>(h), 0);
  std::vector<int> run(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    int last = -kFar - 1;
    for (int x = 0; x < w; ++x) {
      if (is_wire(x, y)) last = x;
      run[static_cast<std::size_t>(x)] = std::min(kFar, x - last);
    }
    last = w + kFar;
    float* sq = &row_sq[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)];
    for (int x = w - 1; x >= 0; --x) {
      if (run[static_cast<std::size_t>(x)] == 0) last = x;
      const int d = std::min(run[static_cast<std::size_t>(x)], std::min(kFar, last - x));
      sq[x] = static_cast<float>(d * d);
    }
    row_has_wire[static_cast<std::size_t>(y)] = last < w;
  }
  // Exact for every d <= the bound: the nearest wire pixel's row is within it, and every term
  // is the squared distance of some wire pixel.
  const auto& value = near_distance_values();
  constexpr int kBound2 = kNearDistancePx * kNearDistancePx;
  out.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::vector<float> best(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    std::fill(best.begin(), best.end(), static_cast<float>(kFar * kFar));
    const int y0 = std::max(0, y - kNearDistancePx), y1 = std::min(h - 1, y + kNearDistancePx);
    for (int yy = y0; yy <= y1; ++yy) {
      if (!row_has_wire[static_cast<std::size_t>(yy)]) continue;  // all "farther" there
      const float dy2 = static_cast<float>((yy - y) * (yy - y));
      const float* r = &row_sq[static_cast<std::size_t>(yy) * static_cast<std::size_t>(w)];
      float* b = best.data();
      for (int x = 0; x < w; ++x) b[x] = std::min(b[x], dy2 + r[x]);
    }
    float* o = &out[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)];
    for (int x = 0; x < w; ++x) {
      const int d2 = static_cast<int>(best[static_cast<std::size_t>(x)]);
      o[x] = d2 <= kBound2 ? value[static_cast<std::size_t>(d2)] : static_cast<float>(kNearDistancePx);
    }
  }
}

}  // namespace evar::imaging
