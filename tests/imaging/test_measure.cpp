#include <gtest/gtest.h>

#include <cmath>

#include "imaging/measure.hpp"

using namespace evar;
using namespace evar::imaging;

TEST(PolygonCentroid, RectangleAndTriangleAreAnalytic) {
  // Rectangle [2, 8] × [1, 5]: centroid (5, 3) exactly, either orientation.
  std::vector<Vec2> rect{{2, 1}, {8, 1}, {8, 5}, {2, 5}};
  EXPECT_NEAR((polygon_centroid(rect) - Vec2(5, 3)).norm(), 0.0, 1e-12);
  std::reverse(rect.begin(), rect.end());
  EXPECT_NEAR((polygon_centroid(rect) - Vec2(5, 3)).norm(), 0.0, 1e-12);
  // Triangle: area centroid = vertex mean.
  const std::vector<Vec2> tri{{0, 0}, {9, 0}, {0, 6}};
  EXPECT_NEAR((polygon_centroid(tri) - Vec2(3, 2)).norm(), 0.0, 1e-12);
  // An L-shape is where the area centroid differs from the vertex mean: two rectangles
  // [0,4]×[0,1] (area 4, centre (2, .5)) and [0,1]×[1,4] (area 3, centre (.5, 2.5)).
  const std::vector<Vec2> ell{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  EXPECT_NEAR((polygon_centroid(ell) - Vec2((4 * 2 + 3 * 0.5) / 7, (4 * 0.5 + 3 * 2.5) / 7)).norm(), 0.0, 1e-12);
}

// A unit square's outline: distances are analytic (to an edge, to a corner, inside).
TEST(DistanceToPolyline, OpenAndClosedSquareOutline) {
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_NEAR(distance_to_polyline(Vec2(0.5, -2.0), square, true), 2.0, 1e-12);           // below the first edge
  EXPECT_NEAR(distance_to_polyline(Vec2(2.0, 2.0), square, true), std::sqrt(2.0), 1e-12); // beyond a corner
  EXPECT_NEAR(distance_to_polyline(Vec2(0.5, 0.4), square, true), 0.4, 1e-12);            // inside, nearest edge
  // Open: no closing edge from (0, 1) back to (0, 0), so the left side is farther.
  EXPECT_NEAR(distance_to_polyline(Vec2(-0.5, 0.5), square, true), 0.5, 1e-12);
  EXPECT_NEAR(distance_to_polyline(Vec2(-0.5, 0.5), square, false), std::hypot(0.5, 0.5), 1e-12);
  EXPECT_NEAR(distance_to_polyline(Vec2(3.0, 4.0), {Vec2::Zero()}, false), 5.0, 1e-12);    // one point
  EXPECT_TRUE(std::isinf(distance_to_polyline(Vec2::Zero(), {}, true)));
}

TEST(ConvexHull, DropsInteriorPointsAndHasPositiveArea) {
  std::vector<Vec2> pts{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 5}, {3, 7}, {5, 0}};
  const auto hull = convex_hull(pts);
  ASSERT_EQ(hull.size(), 4u);
  double a2 = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i)
    a2 += hull[i].x() * hull[(i + 1) % 4].y() - hull[(i + 1) % 4].x() * hull[i].y();
  EXPECT_NEAR(a2, 200.0, 1e-9);  // twice the 10 × 10 area, positive orientation
}

TEST(EndWidth, MeasuresAcrossTheAxisInTheEndBands) {
  // A trapezoid outline, axis along +v: proximal (v = 0) width 20, distal (v = 10) width 12.
  std::vector<Vec2> pts;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    pts.emplace_back(-10 + 4 * t, 10 * t);
    pts.emplace_back(10 - 4 * t, 10 * t);
  }
  // Band 20 % at each end: widths at the band's inner edges are 20 and 12 at the ends.
  EXPECT_NEAR(end_width(pts, Vec2::UnitY(), 0.2, false), 20.0, 1e-9);
  EXPECT_NEAR(end_width(pts, Vec2::UnitY(), 0.2, true), 12.0 + 8.0 * 0.2, 1e-9);
}

TEST(EndWidth, ATiltedRingsBandHoldsItsWholeApexEllipse) {
  // Two apex circles of radius 10, axis along +v tilted 30° out of the image plane: each
  // projects as an ellipse of semi-axes 10 (across) and 10 sin 30° = 5 (along), centres
  // 10 apart. Band = 2·5 + 0.2·10 = 12 from each extreme: it reaches past the ellipse's
  // centre, where the width is the major axis, 20.
  std::vector<Vec2> pts;
  for (int i = 0; i < 360; ++i) {
    const double th = i * M_PI / 180.0;
    pts.emplace_back(10.0 * std::sin(th), 5.0 + 5.0 * std::cos(th));
    pts.emplace_back(10.0 * std::sin(th), 15.0 + 5.0 * std::cos(th));
  }
  EXPECT_NEAR(end_band_length(20.0, 20.0, 0.2, 0.5), 12.0, 1e-12);
  EXPECT_NEAR(end_width(pts, Vec2::UnitY(), 0.2, false, 0.5), 20.0, 1e-9);
  EXPECT_NEAR(end_width(pts, Vec2::UnitY(), 0.2, true, 0.5), 20.0, 1e-9);
  // Without the ellipse term the 4-long band stops 1 above the centre: 20·sqrt(1 − 0.2²),
  // to the 1° sampling of θ there (20 · |cos θ| · 1° ≈ 0.07).
  EXPECT_NEAR(end_width(pts, Vec2::UnitY(), 0.2, false, 0.0), 20.0 * std::sqrt(0.96), 0.1);
}

// The device check's diameter bounds: 0.6–1.1 × the diameter that holds the ring (the
// unloaded one, or the lumen's where that is narrower) × px/mm, + a wire on the upper one.
TEST(CheckAgainstDevice, DiameterBoundsFollowTheLumenThatHoldsTheRing) {
  ExpectedStent st;
  st.diameter_mm = 26.0;
  st.height_mm = 10.0;
  const double ppm = 5.0, wire_px = 2.0;
  auto with = [&](double d_px) {
    StentObservation o;
    o.proximal_diameter_px = o.distal_diameter_px = d_px;
    o.barycenter_px = Vec2(100, 100);
    o.axis_direction_px = Vec2::UnitY();
    o.hull_px = {{100 - 0.5 * d_px, 80}, {100 + 0.5 * d_px, 80}, {100 + 0.5 * d_px, 120}, {100 - 0.5 * d_px, 120}};
    return o;
  };
  // Unloaded 26 mm = 130 px: 78..145 px with no lumen known.
  EXPECT_EQ(check_against_device(with(100.0), st, ppm, 0.0, wire_px), "");
  EXPECT_NE(check_against_device(with(75.0), st, ppm, 0.0, wire_px), "");
  EXPECT_NE(check_against_device(with(146.0), st, ppm, 0.0, wire_px), "");
  // In a 16 mm lumen (radius 8: 80 px) the ring is held at 80 px: 48..90 px. A ring pressed
  // into the iliac (the phantoms' tube s4: 0.57 × unloaded = 74 px) is a deployed ring there.
  EXPECT_EQ(check_against_device(with(74.0), st, ppm, 0.0, wire_px, 8.0), "");
  EXPECT_NE(check_against_device(with(47.0), st, ppm, 0.0, wire_px, 8.0), "");
  EXPECT_NE(check_against_device(with(91.0), st, ppm, 0.0, wire_px, 8.0), "");
  // A lumen wider than the stent does not widen the bounds.
  EXPECT_NE(check_against_device(with(146.0), st, ppm, 0.0, wire_px, 20.0), "");
  EXPECT_NE(check_against_device(with(75.0), st, ppm, 0.0, wire_px, 20.0), "");
}
