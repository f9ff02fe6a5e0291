#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "imaging/cell_grid.hpp"
#include "imaging/measure.hpp"

namespace evar::imaging {
namespace {

// The grids replaced brute-force scans in the deformation's matches and the pixel cuts; the
// detections on the 240 phantom cases came out the same only if every query finds what the
// scan found. So the queries are checked against the scan itself, on random points and
// curves, including points far outside the grid.

std::vector<Vec2> wobbly_loop(std::mt19937& rng, const Vec2& centre, double radius_px, int samples) {
  std::uniform_real_distribution<double> wobble(-0.3, 0.3);
  std::vector<Vec2> loop;
  for (int k = 0; k < samples; ++k) {
    const double a = 6.283185307179586 * k / samples;
    const double r = radius_px * (1.0 + 0.3 * std::sin(5.0 * a) + 0.05 * wobble(rng));
    loop.emplace_back(centre.x() + r * std::cos(a), centre.y() + 0.6 * r * std::sin(a));
  }
  return loop;
}

TEST(CellGrid, VisitsEveryPointWithinTheReach) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-20.0, 140.0);
  std::vector<Vec2> points;
  for (int i = 0; i < 800; ++i) points.emplace_back(std::round(coord(rng)), std::round(coord(rng)));
  Vec2 lo = points.front(), hi = points.front();
  for (const Vec2& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  CellGrid grid;
  grid.reset(lo, hi, 4.0);
  grid.build(points.size(), [&](std::size_t i, Vec2& a, Vec2& b) { a = b = points[i]; });
  std::uniform_real_distribution<double> query(-60.0, 180.0);
  int checked = 0;
  for (int q = 0; q < 2000; ++q) {
    const Vec2 p(query(rng), query(rng));
    const double reach = q % 2 ? 3.0 : 8.0;
    std::set<std::size_t> visited;
    grid.visit_near(p, reach, [&](std::size_t i) { visited.insert(i); });
    for (std::size_t i = 0; i < points.size(); ++i)
      if ((points[i] - p).norm() <= reach) {
        EXPECT_TRUE(visited.count(i)) << "point " << i << " within " << reach << " px of (" << p.transpose() << ")";
        ++checked;
      }
  }
  EXPECT_GT(checked, 100);  // the queries did reach points
}

// The deformation's matches: the nearest point (ties: the lowest index) and the nearest
// segment of a loop, searched outwards with the early stop, against a scan of every item.
TEST(CellGrid, OutwardSearchFindsWhatAScanFinds) {
  std::mt19937 rng(5);
  const std::vector<Vec2> loop = wobbly_loop(rng, Vec2(70, 60), 35.0, 300);
  std::uniform_real_distribution<double> coord(20.0, 120.0);
  std::vector<Vec2> points;  // pixel centres: many ties
  for (int i = 0; i < 1500; ++i) points.emplace_back(std::round(coord(rng)), std::round(coord(rng)));
  for (int i = 0; i < 300; ++i) points.push_back(points[static_cast<std::size_t>(i) * 3]);  // exact duplicates
  Vec2 lo = points.front(), hi = points.front();
  for (const Vec2& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double widest = 8.0;
  CellGrid point_grid, segment_grid;
  point_grid.reset(lo, hi, 4.0);
  point_grid.build(points.size(), [&](std::size_t i, Vec2& a, Vec2& b) { a = b = points[i]; });
  segment_grid.reset(lo - Vec2::Constant(widest), hi + Vec2::Constant(widest), 4.0);
  const std::size_t n = loop.size();
  segment_grid.build(n, [&](std::size_t k, Vec2& a, Vec2& b) {
    a = loop[k].cwiseMin(loop[(k + 1) % n]);
    b = loop[k].cwiseMax(loop[(k + 1) % n]);
  });
  auto segment_d2 = [&](std::size_t k, const Vec2& w) {
    const Vec2& a = loop[k];
    const Vec2 ab = loop[(k + 1) % n] - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((w - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    return (a + t * ab - w).squaredNorm();
  };
  int found = 0;
  for (const double reach : {3.0, 5.5, widest}) {
    const double reach2 = reach * reach;
    // Forward: each loop sample (and points off the grid) to its nearest point.
    std::vector<Vec2> queries = loop;
    queries.emplace_back(-500.0, 60.0);
    queries.emplace_back(lo.x() - 0.5 * reach, lo.y() - 0.5 * reach);
    for (const Vec2& q : queries) {
      std::size_t scan = points.size(), grid = points.size();
      double scan_best = reach2, grid_best = reach2;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (const double d2 = (points[i] - q).squaredNorm(); d2 < scan_best) { scan_best = d2; scan = i; }
      point_grid.visit_outward(q, reach, [&](std::size_t i) {
        const double d2 = (points[i] - q).squaredNorm();
        if (d2 < grid_best || (d2 == grid_best && i < grid)) { grid_best = d2; grid = i; }
        return std::sqrt(grid_best);
      });
      if (grid_best >= reach2) grid = points.size();
      EXPECT_EQ(grid, scan) << "nearest point to (" << q.transpose() << ") within " << reach << " px";
      found += scan < points.size();
    }
    // Reverse: each point to its nearest segment.
    for (const Vec2& w : points) {
      std::size_t scan = n, grid = n;
      double scan_best = reach2, grid_best = reach2;
      for (std::size_t k = 0; k < n; ++k)
        if (const double d2 = segment_d2(k, w); d2 < scan_best) { scan_best = d2; scan = k; }
      segment_grid.visit_outward(w, reach, [&](std::size_t k) {
        const double d2 = segment_d2(k, w);
        if (d2 < grid_best || (d2 == grid_best && k < grid)) { grid_best = d2; grid = k; }
        return std::sqrt(grid_best);
      });
      if (grid_best >= reach2) grid = n;
      EXPECT_EQ(grid, scan) << "nearest segment to (" << w.transpose() << ") within " << reach << " px";
      found += scan < n;
    }
  }
  EXPECT_GT(found, 1000);
}

TEST(NearCurves, AnswersAsTheDistanceToEachPolylineDoes) {
  std::mt19937 rng(11);
  const std::vector<Vec2> a = wobbly_loop(rng, Vec2(60, 50), 30.0, 240), b = wobbly_loop(rng, Vec2(85, 70), 20.0, 160),
                          empty;
  const double reach = 4.0;
  const NearCurves near({&a, &b, &empty}, reach);
  std::uniform_real_distribution<double> x(-30.0, 160.0), y(-30.0, 140.0);
  int inside = 0;
  for (int q = 0; q < 20000; ++q) {
    const Vec2 p(std::round(x(rng)), std::round(y(rng)));
    for (const double d : {1.5, 2.7, reach}) {
      const bool scan = distance_to_polyline(p, a, true) <= d || distance_to_polyline(p, b, true) <= d;
      EXPECT_EQ(near.within(p, d), scan) << "at (" << p.transpose() << "), " << d << " px";
      inside += scan;
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_FALSE(NearCurves({&empty}, reach).within(Vec2(0, 0), reach));
}

}  // namespace
}  // namespace evar::imaging
