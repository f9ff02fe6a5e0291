#pragma once
// Internal: items (points, segments) bucketed on a square grid of cells, for the nearest
// item within a reach.
//
// Why: ring_deform.cpp matches each model sample to its nearest wire pixel and each wire
// pixel to its nearest model segment, a dozen times per ring; by brute force that is
// (samples × pixels) per pass — about 10 % of the rendered bifurcated-20 view's detection
// (session 14, perf). With the grid each query looks only at the cells its reach overlaps.
//
// Layout: compressed rows (cell_start_ into items_), rebuilt in place without allocating
// once its buffers have grown.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace evar::imaging {

class CellGrid {
 public:
  /// Covers [lo, hi] (px) with cells of `cell_px`. Items outside are clipped to it.
  void reset(const Vec2& lo, const Vec2& hi, double cell_px) {
    lo_ = lo;
    inv_cell_ = 1.0 / cell_px;
    nx_ = std::max(1, static_cast<int>(std::floor((hi.x() - lo.x()) * inv_cell_)) + 1);
    ny_ = std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) * inv_cell_)) + 1);
  }

  /// Buckets items 0..count−1, item i into every cell its box box_of(i, min, max) overlaps.
  template <class BoxOf>
  void build(std::size_t count, BoxOf box_of) {
    const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
    cell_start_.assign(cells + 1, 0);
    boxes_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      Vec2 a, b;
      box_of(i, a, b);
      boxes_[i] = cell_range(a, b);
      for_cells(boxes_[i], [&](std::size_t c) { ++cell_start_[c + 1]; });
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    items_.resize(cell_start_[cells]);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < count; ++i)
      for_cells(boxes_[i], [&](std::size_t c) { items_[fill_[c]++] = i; });
  }

  /// For a nearest-item search: calls visit(i) for the items in the cells around p, ring of
  /// cells by ring of cells outwards, until the ring cannot hold an item nearer than the best
  /// so far, which visit returns (its distance, px; +∞ while none). Every item that lies
  /// within `reach` of p and strictly nearer than the final best is visited (an item's
  /// nearest point to p lies in one of its cells, and the cells of ring r are at least
  /// (r − 1) cells from p), so the nearest item — with ties, the lowest index the caller
  /// keeps — is what a scan of every item would give.
  template <class Visit>
  void visit_outward(const Vec2& p, double reach, Visit visit) const {
    const Range all = cell_range(p - Vec2(reach, reach), p + Vec2(reach, reach));
    if (all.x0 > all.x1 || all.y0 > all.y1) return;  // the reach misses the grid
    const double fx = std::clamp((p.x() - lo_.x()) * inv_cell_, -1e6, 1e6), fy = std::clamp((p.y() - lo_.y()) * inv_cell_, -1e6, 1e6);
    const int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
    const double cell = 1.0 / inv_cell_;
    double best = std::numeric_limits<double>::infinity();
    auto cell_items = [&](int x, int y) {
      if (x < all.x0 || x > all.x1 || y < all.y0 || y > all.y1) return;
      const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
      for (std::size_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) best = visit(items_[k]);
    };
    const int rings = std::max({cx - all.x0, all.x1 - cx, cy - all.y0, all.y1 - cy});
    for (int r = 0; r <= rings; ++r) {
      if (r == 0) {
        cell_items(cx, cy);
      } else {
        for (int x = cx - r; x <= cx + r; ++x) {
          cell_items(x, cy - r);
          cell_items(x, cy + r);
        }
        for (int y = cy - r + 1; y <= cy + r - 1; ++y) {
          cell_items(cx - r, y);
          cell_items(cx + r, y);
        }
      }
      if (best < r * cell) return;  // ring r + 1 lies at least r cells away
    }
  }

  /// Calls visit(i) for every item in a cell that the square p ± reach overlaps (an item
  /// spanning several cells may be visited more than once).
  template <class Visit>
  void visit_near(const Vec2& p, double reach, Visit visit) const {
    for_cells(cell_range(p - Vec2(reach, reach), p + Vec2(reach, reach)), [&](std::size_t c) {
      for (std::size_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(items_[k]);
    });
  }

 private:
  struct Range {
    int x0, y0, x1, y1;  // inclusive; empty when x0 > x1 or y0 > y1
  };
  Range cell_range(const Vec2& a, const Vec2& b) const {
    // Clamped before the cast: a point far outside is an empty range, not an overflow.
    auto cx = [&](double v) { return static_cast<int>(std::floor(std::clamp((v - lo_.x()) * inv_cell_, -1.0, double(nx_)))); };
    auto cy = [&](double v) { return static_cast<int>(std::floor(std::clamp((v - lo_.y()) * inv_cell_, -1.0, double(ny_)))); };
    return {std::max(0, cx(a.x())), std::max(0, cy(a.y())), std::min(nx_ - 1, cx(b.x())), std::min(ny_ - 1, cy(b.y()))};
  }
  template <class F>
  void for_cells(const Range& r, F f) const {
    for (int y = r.y0; y <= r.y1; ++y)
      for (int x = r.x0; x <= r.x1; ++x) f(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x));
  }

  Vec2 lo_ = Vec2::Zero();
  double inv_cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::size_t> cell_start_, items_, fill_;
  std::vector<Range> boxes_;
};

/// Closed polylines (px) with their segments on a CellGrid: is a point within a distance of
/// any of them? The same segment distance as measure.hpp's distance_to_polyline, so the
/// same answer, at the cost of the cells near the point instead of every segment.
class NearCurves {
 public:
  /// `curves` must outlive this; empty curves are skipped. `reach_px`: the largest distance
  /// asked (the grid covers the curves' box widened by it).
  NearCurves(std::vector<const std::vector<Vec2>*> curves, double reach_px, double cell_px = 4.0)
      : curves_(std::move(curves)) {
    Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto* c : curves_)
      for (std::size_t k = 0; c && k < c->size(); ++k) {
        segments_.push_back({c, k});
        lo = lo.cwiseMin((*c)[k]);
        hi = hi.cwiseMax((*c)[k]);
      }
    if (segments_.empty()) return;
    grid_.reset(lo - Vec2::Constant(reach_px), hi + Vec2::Constant(reach_px), cell_px);
    grid_.build(segments_.size(), [&](std::size_t i, Vec2& a, Vec2& b) {
      a = start(i).cwiseMin(end(i));
      b = start(i).cwiseMax(end(i));
    });
  }

  /// Whether p lies within d_px (≤ the constructor's reach) of a segment.
  bool within(const Vec2& p, double d_px) const {
    bool hit = false;
    if (segments_.empty()) return false;
    grid_.visit_near(p, d_px, [&](std::size_t i) {
      if (hit) return;
      const Vec2& a = start(i);
      const Vec2 ab = end(i) - a;
      const double l2 = ab.squaredNorm();
      const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      hit = std::sqrt((a + t * ab - p).squaredNorm()) <= d_px;
    });
    return hit;
  }

 private:
  struct Segment {
    const std::vector<Vec2>* curve;
    std::size_t k;
  };
  const Vec2& start(std::size_t i) const { return (*segments_[i].curve)[segments_[i].k]; }
  const Vec2& end(std::size_t i) const {
    const auto& c = *segments_[i].curve;
    return c[(segments_[i].k + 1) % c.size()];
  }
  std::vector<const std::vector<Vec2>*> curves_;
  std::vector<Segment> segments_;
  CellGrid grid_;
};

}  // namespace evar::imaging
