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
