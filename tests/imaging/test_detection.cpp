#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "carm/camera.hpp"
#include "device/device.hpp"
#include "imaging/context.hpp"
#include "imaging/debug_image.hpp"
#include "io/json_io.hpp"
#include "imaging/detection.hpp"
#include "imaging/detections_json.hpp"
#include "imaging/measure.hpp"
#include "synthetic.hpp"

using namespace evar;
using namespace evar::imaging;
using namespace evar::imaging::test;

namespace {

// Set EVAR_IMAGING_DEBUG_DIR to look at what a test saw (debug image per test).
std::vector<StentObservation> detect(const Image2D& img, const DetectionContext& ctx, const DetectionParams& p = {}) {
  auto obs = detect_stents(img, ctx, p);
  if (const char* dir = std::getenv("EVAR_IMAGING_DEBUG_DIR"))
    write_debug_image(std::string(dir) + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".png",
                      img, ctx, obs);
  return obs;
}

double wire_length_mm(const DrawnStent& s) {
  const double r = 0.5 * s.diameter_mm;
  const double chord = 2.0 * r * std::sin(0.5 * M_PI / s.peaks);
  return 2.0 * s.peaks * std::hypot(chord, s.height_mm);
}

ExpectedStent expected(const DrawnStent& s, int branch, double position_mm) {
  ExpectedStent e;
  e.branch = branch;
  e.position_mm = position_mm;
  e.height_mm = s.height_mm;
  e.diameter_mm = s.diameter_mm;
  e.wire_length_mm = wire_length_mm(s);
  e.markers = static_cast<int>(s.markers_px.size());
  return e;
}

// A straight tube: `n` stents along +v at x = 200, spacing `spacing_mm`, starting at v0.
Scene tube_scene(int n, double spacing_mm, double v0 = 60.0) {
  Scene sc;
  sc.width = 400;
  sc.height = 500;
  for (int i = 0; i < n; ++i) {
    DrawnStent s;
    s.center_px = Vec2(200.0, v0 + i * spacing_mm * sc.px_per_mm);
    s.phase_rad = 0.3 * i;  // rings differ in rotation, as deployed stents do
    sc.stents.push_back(s);
  }
  return sc;
}

DetectionContext tube_context(const Scene& sc, double spacing_mm) {
  DetectionContext ctx;
  ctx.image_width_px = sc.width;
  ctx.image_height_px = sc.height;
  ctx.wire_diameter_mm = sc.wire_mm;
  ctx.marker_diameter_mm = 2.0 * sc.marker_radius_px / sc.px_per_mm;
  ctx.paths.push_back(straight_path(Vec2(200, -20), Vec2(200, sc.height + 20.0), sc.px_per_mm));
  ctx.branches.push_back({"main", {}});
  for (std::size_t i = 0; i < sc.stents.size(); ++i) {
    // Device positions are relative to the device: the offset along the centerline is
    // what the fit finds.
    ctx.stents.push_back(expected(sc.stents[i], 0, 12.0 + spacing_mm * static_cast<double>(i)));
    ctx.branches[0].stents.push_back(static_cast<int>(i));
  }
  return ctx;
}

// Barycenter = hull area centroid. Its deviation from the ring's centre is bounded by the
// trapezoid asymmetry h·|a−b|/(6(a+b)) (a, b: widths of the proximal and distal apex sets,
// h: projected height; detection.hpp), plus the hull vertices' pixel quantisation and the
// wire-tip loss of the vesselness (≤ 0.5 px: opposite errors partly cancel).
double barycenter_tolerance_px(const DrawnStent& s, double px_per_mm) {
  const Vec2 n(-s.axis_px.y(), s.axis_px.x());
  auto width = [&](bool distal) {
    double lo = 1e9, hi = -1e9;
    for (const Vec2& p : apex_points(s, px_per_mm, distal)) { lo = std::min(lo, p.dot(n)); hi = std::max(hi, p.dot(n)); }
    return hi - lo;
  };
  const double a = width(false), b = width(true);
  double tlo = 1e9, thi = -1e9;
  for (const Vec2& p : wire_points(s, px_per_mm)) { tlo = std::min(tlo, p.dot(s.axis_px)); thi = std::max(thi, p.dot(s.axis_px)); }
  return (thi - tlo) * std::abs(a - b) / (6.0 * (a + b)) + 0.5;
}
// Diameter: each side's wire centre is located to ≤ 0.5 px (weighted centroid across an
// antialiased wire 1.75 px wide), so the width to ≤ 1 px.
constexpr double kDiameterTolPx = 1.0;

void expect_matches_drawn(const StentObservation& o, const DrawnStent& s, const Scene& sc, double f) {
  ASSERT_TRUE(o.observed) << "stent " << o.stent_index << ": " << o.reason;
  EXPECT_LT((o.barycenter_px - s.center_px).norm(), barycenter_tolerance_px(s, sc.px_per_mm)) << "stent " << o.stent_index;
  const auto truth = wire_points(s, sc.px_per_mm);
  std::vector<Vec2> rel;
  for (const Vec2& p : truth) rel.push_back(p - s.center_px);
  const Vec2 axis2d = s.axis_px;
  const double st = std::sin(s.tilt_rad);
  EXPECT_NEAR(o.proximal_diameter_px, end_width(rel, axis2d, f, false, st), kDiameterTolPx) << "stent " << o.stent_index;
  EXPECT_NEAR(o.distal_diameter_px, end_width(rel, axis2d, f, true, st), kDiameterTolPx) << "stent " << o.stent_index;
  EXPECT_GT(o.axis_direction_px.dot(axis2d), std::cos(2.0 * M_PI / 180.0)) << "stent " << o.stent_index;
}

}  // namespace

TEST(DetectStents, FindsEveryRingOfATubeWithItsIndex) {
  const double spacing = 17.0;  // 15 mm rings, 2 mm gaps
  const Scene sc = tube_scene(4, spacing);
  const DetectionContext ctx = tube_context(sc, spacing);
  const DetectionParams params;
  const auto obs = detect(render(sc), ctx, params);
  ASSERT_EQ(obs.size(), 4u);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    EXPECT_EQ(obs[i].stent_index, static_cast<int>(i));
    expect_matches_drawn(obs[i], sc.stents[i], sc, params.end_band_fraction);
    EXPECT_GT(obs[i].wire_pixels_px.size(), 200u);
  }
}

// Rings of a tube tilted `tilt_deg` out of the image plane, `spacing_mm` apart in 3D.
std::pair<Scene, DetectionContext> tilted_tube(double tilt_deg, double spacing_mm) {
  const double tilt = tilt_deg * M_PI / 180.0;
  Scene sc = tube_scene(3, spacing_mm * std::cos(tilt), 90.0);
  for (auto& s : sc.stents) s.tilt_rad = tilt;
  DetectionContext ctx = tube_context(sc, spacing_mm);
  ctx.paths[0] = straight_path(Vec2(200, -20), Vec2(200, sc.height + 20.0), sc.px_per_mm, tilt);
  return {sc, ctx};
}

TEST(DetectStents, TiltedRingsOfAnObliqueViewKeepTheirCentre) {
  // Axis tilted 20° out of the image plane: rings are ellipses whose arc-length ranges
  // overlap (h + D·tan 20° = 22.3 mm > 21 mm spacing); the front/back arc-length
  // candidates of each pixel (separation.hpp) keep them apart.
  const auto [sc, ctx] = tilted_tube(20.0, 21.0);
  const auto obs = detect(render(sc), ctx);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    ASSERT_TRUE(obs[i].observed) << obs[i].reason;
    EXPECT_LT((obs[i].barycenter_px - sc.stents[i].center_px).norm(), barycenter_tolerance_px(sc.stents[i], sc.px_per_mm));
  }
}

TEST(DetectStents, RingsCrossingInProjectionAreRightOrReported) {
  // 30° and 19 mm: one ring's front arc crosses its neighbour's back arc over a fifth or
  // more of its wire. Each stent is either observed where it is, or not observed with a
  // reason — never observed with its neighbour's wires (which would move its hull by
  // several pixels).
  const auto [sc, ctx] = tilted_tube(30.0, 19.0);
  const auto obs = detect(render(sc), ctx);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (obs[i].observed)
      EXPECT_LT((obs[i].barycenter_px - sc.stents[i].center_px).norm(), barycenter_tolerance_px(sc.stents[i], sc.px_per_mm));
    else  // the crossing itself, or wire joined to a neighbour refused for it (once a
          // ring's crossing pieces go back to it, one of the two may be the one overlapping)
      EXPECT_TRUE(obs[i].reason.find("overlaps a neighbour") != std::string::npos ||
                  obs[i].reason.find("cannot be separated") != std::string::npos)
          << obs[i].reason;
  }
}

TEST(DetectStents, InterleavedNeighboursAreReportedNotGuessed) {
  // Spacing 11 mm for 15 mm rings: the rings' apices interleave over 4 mm; no split along
  // the centerline gives each its own wires, so both must say so.
  Scene sc = tube_scene(3, 17.0);
  sc.stents[2].center_px.y() = sc.stents[1].center_px.y() + 11.0 * sc.px_per_mm;
  DetectionContext ctx = tube_context(sc, 17.0);
  ctx.stents[2].position_mm = ctx.stents[1].position_mm + 11.0;
  const auto obs = detect(render(sc), ctx);
  EXPECT_TRUE(obs[0].observed) << obs[0].reason;
  for (int i : {1, 2}) {
    EXPECT_FALSE(obs[static_cast<std::size_t>(i)].observed);
    EXPECT_NE(obs[static_cast<std::size_t>(i)].reason.find("merge"), std::string::npos) << obs[static_cast<std::size_t>(i)].reason;
    EXPECT_TRUE(obs[static_cast<std::size_t>(i)].wire_pixels_px.empty());
  }
}

TEST(DetectStents, AStentBeyondTheImageIsNotObservedWithAReason) {
  const double spacing = 17.0;
  const Scene sc = tube_scene(4, spacing, 130.0);  // rings 0..3 visible; the device has 6
  DetectionContext ctx = tube_context(sc, spacing);
  for (int extra = 0; extra < 2; ++extra) {
    ctx.stents.push_back(ctx.stents.back());
    ctx.stents.back().position_mm += spacing;
    ctx.branches[0].stents.push_back(static_cast<int>(ctx.stents.size()) - 1);
  }
  const auto obs = detect(render(sc), ctx);
  ASSERT_EQ(obs.size(), 6u);
  for (int i = 0; i < 4; ++i) expect_matches_drawn(obs[static_cast<std::size_t>(i)], sc.stents[static_cast<std::size_t>(i)], sc, 0.2);
  for (int i = 4; i < 6; ++i) {
    EXPECT_FALSE(obs[static_cast<std::size_t>(i)].observed);
    EXPECT_FALSE(obs[static_cast<std::size_t>(i)].reason.empty());
  }
}

TEST(DetectStents, BifurcatedLegsGoToTheirOwnBranch) {
  // Main body: 2 rings of 24 mm down the trunk; then two centerline lines diverge at 40°
  // and carry a 3-ring ipsilateral leg (right) and a 2-ring contralateral leg (left), 12 mm,
  // the legs' first rings side by side (15 mm apart), as kissing legs are.
  Scene sc;
  sc.width = 480;
  sc.height = 560;
  sc.px_per_mm = 4.0;
  const Vec2 top(240, -10), fork(240, 170);
  const double ang = 20.0 * M_PI / 180.0;
  const Vec2 dir_r(std::sin(ang), std::cos(ang)), dir_l(-std::sin(ang), std::cos(ang));
  auto ring = [&](Vec2 c, Vec2 axis, double d) {
    DrawnStent s;
    s.center_px = c;
    s.axis_px = axis;
    s.diameter_mm = d;
    s.height_mm = 12.0;
    s.peaks = 5;
    return s;
  };
  const double ppm = sc.px_per_mm;
  sc.stents.push_back(ring(Vec2(240, 80), Vec2::UnitY(), 24.0));
  sc.stents.push_back(ring(Vec2(240, 80 + 14 * ppm), Vec2::UnitY(), 24.0));
  for (int i = 0; i < 3; ++i) sc.stents.push_back(ring(fork + dir_r * ((22 + 14 * i) * ppm), dir_r, 12.0));
  for (int i = 0; i < 2; ++i) sc.stents.push_back(ring(fork + dir_l * ((22 + 14 * i) * ppm), dir_l, 12.0));
  DetectionContext ctx;
  ctx.image_width_px = sc.width;
  ctx.image_height_px = sc.height;
  ctx.wire_diameter_mm = sc.wire_mm;
  const auto trunk = straight_path(top, fork, ppm);
  // Line order deliberately left-first: the fit, not the order, decides which is which.
  ctx.paths.push_back(join(trunk, straight_path(fork, fork + dir_l * 400.0, ppm)));
  ctx.paths.push_back(join(trunk, straight_path(fork, fork + dir_r * 400.0, ppm)));
  ctx.branches = {{"main", {0, 1}}, {"ipsilateral", {2, 3, 4}}, {"contralateral", {5, 6}}};
  const double trunk_mm = (fork - top).norm() / ppm;  // device positions below: same origin
  ctx.stents.push_back(expected(sc.stents[0], 0, 90.0 / ppm - 10.0 / ppm));
  ctx.stents.push_back(expected(sc.stents[1], 0, ctx.stents[0].position_mm + 14.0));
  for (int i = 0; i < 3; ++i) ctx.stents.push_back(expected(sc.stents[2 + i], 1, trunk_mm + 22 + 14 * i));
  for (int i = 0; i < 2; ++i) ctx.stents.push_back(expected(sc.stents[5 + i], 2, trunk_mm + 22 + 14 * i));
  const auto obs = detect(render(sc), ctx);
  ASSERT_EQ(obs.size(), 7u);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    ASSERT_TRUE(obs[i].observed) << "stent " << i << ": " << obs[i].reason;
    EXPECT_LT((obs[i].barycenter_px - sc.stents[i].center_px).norm(), barycenter_tolerance_px(sc.stents[i], sc.px_per_mm)) << "stent " << i;
  }
}

TEST(DetectStents, MarkersAreFoundToSubPixelAndGivenToTheirStent) {
  const double spacing = 17.0;
  Scene sc = tube_scene(3, spacing);
  // Markers between struts, at sub-pixel positions.
  sc.stents[0].markers_px = {sc.stents[0].center_px + Vec2(-21.3, 4.6)};
  // Two markers 4.75 px = 1.9 r apart, overlapping in projection (a rim marker in front of
  // another): one maximum each, split at their bisector (the cap this takes off each disk
  // moves its centroid by ~0.02 px).
  sc.stents[1].markers_px = {sc.stents[1].center_px + Vec2(-20.2, 3.1), sc.stents[1].center_px + Vec2(-16.2, 0.54)};
  sc.stents[2].markers_px = {sc.stents[2].center_px + Vec2(18.7, -3.2), sc.stents[2].center_px + Vec2(-8.4, 20.9)};
  const DetectionContext ctx = tube_context(sc, spacing);
  const auto obs = detect(render(sc), ctx);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(obs[i].observed) << obs[i].reason;
    ASSERT_EQ(obs[i].markers_px.size(), sc.stents[i].markers_px.size()) << "stent " << i;
    for (const Vec2& truth : sc.stents[i].markers_px) {
      double best = 1e9;
      for (const Vec2& m : obs[i].markers_px) best = std::min(best, (m - truth).norm());
      // Weighted centroid of a 4×-supersampled disk: ≤ 1/8 px quantisation of its drawn
      // centre, plus a strut crossing the 1.5 r window: a 1.75 px strip of contrast 0.35
      // against the disk's 0.6, ~10 % of the window's mass 3 px off-centre, ≤ 0.3 px; plus
      // noise. 0.75 px, within the 1 px criterion.
      EXPECT_LT(best, 0.75) << "stent " << i;
    }
  }
}

// A marker seen over a dark band (a vertebra's end plate crossing the graft, fenestrated
// phantom s7): the band's share of the centroid window weighed like the disk's rim and
// pulled the centre 1.18 px towards the band's middle. The band: Gaussian profile across
// the image, σ = 4 px, absorbing half the background at its middle, centred 2 px above the
// marker. The centre is taken over the disk's upper half (above half its height over the
// local background), which the band (contrast ≤ 0.5 × the marker's 0.6 over the window,
// varying ≤ 0.15 across it) does not reach: it must stay within the band-free bound above.
TEST(DetectStents, AMarkerOverADarkBandKeepsItsCentre) {
  const double spacing = 17.0;
  Scene sc = tube_scene(3, spacing);
  const Vec2 truth = sc.stents[0].center_px + Vec2(-21.3, 4.6);
  sc.stents[0].markers_px = {truth};
  const DetectionContext ctx = tube_context(sc, spacing);
  Image2D img = render(sc);
  const double band_v = truth.y() - 2.0, band_sigma = 4.0;
  for (int v = 0; v < img.height; ++v) {
    const float k = static_cast<float>(1.0 - 0.5 * std::exp(-0.5 * std::pow((v - band_v) / band_sigma, 2)));
    for (int u = 0; u < img.width; ++u) img.pixels[static_cast<std::size_t>(v) * img.width + u] *= k;
  }
  const auto obs = detect(img, ctx);
  ASSERT_TRUE(obs[0].observed) << obs[0].reason;
  ASSERT_EQ(obs[0].markers_px.size(), 1u);
  EXPECT_LT((obs[0].markers_px[0] - truth).norm(), 0.75);
}

TEST(DetectStents, RejectsBadInputClearly) {
  const Scene sc = tube_scene(2, 17.0);
  const DetectionContext ctx = tube_context(sc, 17.0);
  Image2D img = render(sc);
  Image2D wrong = img;
  wrong.width = 300;
  wrong.pixels.resize(300u * 500u);
  try {
    detect_stents(wrong, ctx);
    FAIL() << "wrong size accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("detector is 400 x 500"), std::string::npos) << e.what();
  }
  try {
    detect_stents(Image2D{}, ctx);
    FAIL() << "empty view accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected a non-empty view, found 0 x 0"), std::string::npos) << e.what();
  }
  Image2D flat = img;
  std::fill(flat.pixels.begin(), flat.pixels.end(), 1000.0f);
  EXPECT_THROW(detect_stents(flat, ctx), Error);
  Image2D nan = img;
  nan.pixels[123] = std::nanf("");
  EXPECT_THROW(detect_stents(nan, ctx), Error);
  DetectionContext bad = ctx;
  bad.branches[0].stents = {1, 0};  // not proximal -> distal
  EXPECT_THROW(detect_stents(img, bad), Error);
  // The ring fit's inputs: 3D centerline points must match the projected ones, one by one.
  DetectionContext short_3d = ctx;
  short_3d.paths[0].points_mm.assign(short_3d.paths[0].points_px.size() - 1, Vec3::Zero());
  try {
    detect_stents(img, short_3d);
    FAIL() << "3D centerline of the wrong length accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected no 3D points or one per point"), std::string::npos) << e.what();
  }
  DetectionContext nan_projection = ctx;
  nan_projection.projection(0, 0) = std::nan("");
  EXPECT_THROW(detect_stents(img, nan_projection), Error);
}

namespace {
// Marker at local (clock, axial) on the graft cylinder of `s`, drawn with the stent's own
// twist `twist_rad`, projected like its wire (synthetic.hpp's frame: e3 the tilted axis,
// e1 the in-plane normal, e2 = e3 × e1).
Vec2 marker_px(const DrawnStent& s, double px_per_mm, const Vec3& local_mm, double twist_rad) {
  const Vec3 e3(s.axis_px.x() * std::cos(s.tilt_rad), s.axis_px.y() * std::cos(s.tilt_rad), std::sin(s.tilt_rad));
  const Vec3 e1(-s.axis_px.y(), s.axis_px.x(), 0.0);
  const Vec3 e2 = e3.cross(e1);
  const double rho = std::hypot(local_mm.x(), local_mm.y()), th = std::atan2(local_mm.y(), local_mm.x()) + twist_rad;
  const Vec3 p = rho * (std::cos(th) * e1 + std::sin(th) * e2) + local_mm.z() * e3;
  return s.center_px + px_per_mm * Vec2(p.x(), p.y());
}
Vec3 on_graft(double radius_mm, double clock_deg, double axial_mm) {
  const double c = clock_deg * M_PI / 180.0;
  return Vec3(radius_mm * std::cos(c), radius_mm * std::sin(c), axial_mm);
}
}  // namespace

TEST(DetectStents, MarkersGoToTheirExpectedPositionsAndSpuriousBlobsAreRejected) {
  const double spacing = 17.0;
  Scene sc = tube_scene(3, spacing);
  const double R = 0.5 * sc.stents[0].diameter_mm;
  // Stent 0: one marker of its own and the 4 rim markers of a 6 mm fenestration (as
  // device.cpp places them); stent 1: none; stent 2: two of its own. Each stent has its own
  // twist, unknown to the detector.
  std::vector<std::vector<Vec3>> local(3);
  local[0].push_back(on_graft(R, 90.0, 5.0));
  for (int j = 0; j < 4; ++j) {
    const double w = 2.0 * M_PI * j / 4;
    local[0].push_back(on_graft(R, 200.0 + 3.0 * std::sin(w) / R * 180.0 / M_PI, -1.0 - 3.0 * std::cos(w)));
  }
  local[2] = {on_graft(R, 30.0, -5.0), on_graft(R, 150.0, 4.0)};
  const double twist[3] = {0.4, 0.0, 2.1};
  for (int i = 0; i < 3; ++i)
    for (const Vec3& q : local[static_cast<std::size_t>(i)])
      sc.stents[static_cast<std::size_t>(i)].markers_px.push_back(
          marker_px(sc.stents[static_cast<std::size_t>(i)], sc.px_per_mm, q, twist[i]));
  DetectionContext ctx = tube_context(sc, spacing);
  for (int i = 0; i < 3; ++i) ctx.stents[static_cast<std::size_t>(i)].marker_positions_mm = local[static_cast<std::size_t>(i)];
  // Spurious blobs as dark as markers (drawn by the same renderer): at the centre of the
  // marker-less stent 1, inside stent 0 half a ring radius off its axis, and beside stent 2
  // outside its ring but inside the search band.
  const std::vector<Vec2> spurious = {sc.stents[1].center_px, sc.stents[0].center_px + Vec2(0.5 * R * sc.px_per_mm, 3.0),
                                      sc.stents[2].center_px + Vec2(1.2 * R * sc.px_per_mm, 0.0)};
  Scene drawn = sc;
  DrawnStent decoy;  // a ring-less carrier for the spurious disks
  decoy.center_px = Vec2(-1000, -1000);
  decoy.markers_px = spurious;
  drawn.stents.push_back(decoy);
  const auto obs = detect(render(drawn), ctx);
  ASSERT_EQ(obs.size(), 3u);
  int found = 0, expected_total = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(obs[i].observed) << obs[i].reason;
    EXPECT_EQ(obs[i].markers_expected, static_cast<int>(local[i].size())) << "stent " << i;
    ASSERT_EQ(obs[i].marker_indices.size(), obs[i].markers_px.size());
    expected_total += static_cast<int>(local[i].size());
    for (std::size_t k = 0; k < obs[i].markers_px.size(); ++k) {
      const int j = obs[i].marker_indices[k];
      ASSERT_GE(j, 0);
      ASSERT_LT(j, static_cast<int>(local[i].size()));
      // Given to the right expected marker, at its drawn centre: 0.75 px as in
      // MarkersAreFoundToSubPixelAndGivenToTheirStent (quantisation, a strut in the window).
      EXPECT_LT((obs[i].markers_px[k] - sc.stents[i].markers_px[static_cast<std::size_t>(j)]).norm(), 0.75)
          << "stent " << i << " marker " << j;
      ++found;
      for (const Vec2& f : spurious) EXPECT_GT((obs[i].markers_px[k] - f).norm(), 3.0) << "spurious blob assigned";
    }
  }
  // Every marker found (the issue asks ≥ 95 %), and none of the three decoys given to a stent.
  EXPECT_EQ(found, expected_total);
}

TEST(DetectStents, RejectsMarkerPositionsThatDoNotMatchTheCount) {
  const Scene sc = tube_scene(2, 17.0);
  DetectionContext ctx = tube_context(sc, 17.0);
  ctx.stents[0].markers = 2;
  ctx.stents[0].marker_positions_mm = {Vec3(10, 0, 0)};
  try {
    detect_stents(render(sc), ctx);
    FAIL() << "accepted 1 position for 2 markers";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stent 0 has 2 marker(s) but 1 expected marker position(s)"), std::string::npos)
        << e.what();
  }
}

namespace {
// A camera for a `size` × `size` detector: AP along +z, source 1000 mm before the
// isocenter, fx = 1000 px, principal point (cx, cy).
carm::Camera square_camera(double cx, double cy) {
  Mat34 P;
  P << 1000, 0, cx, 0, 0, 1000, cy, 0, 0, 0, 1, 1000;
  return carm::Camera::from_matrix(P, "test camera");
}
// Runs `f`, which must throw evar::Error whose message contains `part`.
template <class F>
void expect_error_containing(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one containing: " << part;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(DetectionContext, AnImageOfTheWrongSizeForABareProjectionMatrixIsTold) {
  const carm::Camera cam = square_camera(511.5, 511.5);  // made for a 1024² detector
  EXPECT_NO_THROW(check_principal_point(cam, 1024, 1024, "v"));
  // Half the size: the principal point is at the image's corner (0.5 × size off).
  expect_error_containing([&] { check_principal_point(cam, 512, 512, "case.json: views[0]"); },
                          "case.json: views[0]: the camera's principal point (511.5, 511.5) px is not in the central "
                          "40 % of the 512 x 512 px image");
  // Twice the size: 0.25 × size off, outside the 0.2 allowed.
  EXPECT_THROW(check_principal_point(cam, 2048, 2048, "v"), Error);
  // A real detector offset (here 5 % of the width) passes.
  EXPECT_NO_THROW(check_principal_point(square_camera(511.5 + 51.2, 511.5), 1024, 1024, "v"));
  // build_detection_context applies the same check (it is given the image size when the view
  // has no `carm` block).
  const device::Device dev = device::build_device(io::read_device(std::string(EVAR_DATA_DIR) + "/devices/tube-26.json"));
  Centerline cl;
  cl.paths.push_back({{Vec3(0, -50, 0), Vec3(0, 50, 0)}, {13.0, 13.0}});
  EXPECT_NO_THROW(build_detection_context(dev, cl, cam, 1024, 1024, "v"));
  expect_error_containing([&] { build_detection_context(dev, cl, cam, 300, 1024, "case.json: views[1]"); },
                          "case.json: views[1]: the camera's principal point (511.5, 511.5) px is not in the central "
                          "40 % of the 300 x 1024 px image");
}

TEST(DetectionContext, AMatrixForAnotherPixelGridIsToldByPitchAndSid) {
  const carm::Camera cam = square_camera(511.5, 511.5);  // fx = 1000 px
  EXPECT_NO_THROW(check_focal_length(cam, 0.3, 300.0, "v"));   // 1000 px × 0.3 mm = 300 mm
  EXPECT_NO_THROW(check_focal_length(cam, 0.3, 305.0, "v"));   // 1.6 %: within 2 %
  EXPECT_NO_THROW(check_focal_length(cam, 0.3, std::nullopt, "v"));  // nothing to compare
  // A 2×-binned image's pitch with the full-resolution matrix: 600 mm implied, 300 given.
  expect_error_containing([&] { check_focal_length(cam, 0.6, 300.0, "views[0]"); },
                          "views[0]: focal length 1000 px × pixel_pitch_mm 0.6 = 600 mm, but source_to_detector_mm is 300");
}

TEST(DetectStents, TwoMarkersOverlappingInProjectionAreBothFound) {
  // A fenestration rim seen edge-on: markers at clock 89° and 91° on a 20 mm graft are
  // 0.35 mm = 1.75 px apart across the axis, 0.7 marker radii: one blob (the drawn disks
  // take the darker of the two, so the blob holds their union, 1.44 × one disk's area).
  // Two more markers fix the stent's twist.
  const double spacing = 17.0;
  Scene sc = tube_scene(2, spacing);
  const double R = 0.5 * sc.stents[0].diameter_mm;
  const std::vector<Vec3> local = {on_graft(R, 89.0, -2.0), on_graft(R, 91.0, -2.0), on_graft(R, 200.0, 5.0),
                                   on_graft(R, 300.0, -4.0)};
  for (const Vec3& q : local) sc.stents[0].markers_px.push_back(marker_px(sc.stents[0], sc.px_per_mm, q, 0.0));
  ASSERT_LT((sc.stents[0].markers_px[0] - sc.stents[0].markers_px[1]).norm(), sc.marker_radius_px);
  DetectionContext ctx = tube_context(sc, spacing);
  ctx.stents[0].marker_positions_mm = local;
  const auto obs = detect(render(sc), ctx);
  ASSERT_TRUE(obs[0].observed) << obs[0].reason;
  ASSERT_EQ(obs[0].markers_px.size(), local.size());
  for (std::size_t k = 0; k < local.size(); ++k) {
    const int j = obs[0].marker_indices[k];
    // Within the 1 px: the merged blob's centroid is their midpoint (equal disks)
    // and the predicted half-separation is exact in this orthographic view up to the fitted
    // twist (0.1° steps: 0.02 px at this radius).
    EXPECT_LT((obs[0].markers_px[k] - sc.stents[0].markers_px[static_cast<std::size_t>(j)]).norm(), 1.0) << "marker " << j;
  }
}

// The detections file: every stent in device order, a reason for one not observed, the
// geometry and what measured it for one observed (a reader must know whether the barycenter
// is a hull's area centroid or a ring model's wire centroid).
TEST(DetectionsJson, WritesEveryStentWithItsStatusAndWhatMeasuredIt) {
  std::vector<imaging::StentObservation> obs(3);
  for (int i = 0; i < 3; ++i) obs[static_cast<std::size_t>(i)].stent_index = i;
  obs[0].observed = true;
  obs[0].barycenter_px = Vec2(10.5, 20.25);
  obs[0].measured_by = imaging::Measures::deformed_model;
  obs[0].hull_px = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)};
  obs[1].reason = "its wires merge with those of stent 0";
  obs[2].observed = true;
  obs[2].markers_expected = 2;
  const std::string path = (std::filesystem::temp_directory_path() / "evar_detections_test.json").string();
  imaging::write_detections_json(path, "view0.png", 64, 48, obs);
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("format"), "evardeploy-detections/1");
  ASSERT_EQ(j.at("stents").size(), 3u);
  EXPECT_EQ(j["stents"][0].at("measured_by"), "deformed ring model");
  EXPECT_DOUBLE_EQ(j["stents"][0].at("barycenter_px")[1].get<double>(), 20.25);
  EXPECT_EQ(j["stents"][1].at("status"), "not observed");
  EXPECT_EQ(j["stents"][1].at("reason"), obs[1].reason);
  EXPECT_FALSE(j["stents"][1].contains("measured_by"));
  EXPECT_EQ(j["stents"][2].at("measured_by"), "hull");
  EXPECT_EQ(j["stents"][2].at("markers_expected"), 2);
  std::filesystem::remove(path);
}

// A stent not observed keeps its found markers (a leg's end ring's marker: a landmark
// without measures), and writes no geometry.
TEST(DetectionsJson, AStentNotObservedWritesItsMarkersOnly) {
  std::vector<imaging::StentObservation> obs(1);
  obs[0].reason = "it is sewn beside the other legs' rings";
  obs[0].markers_px = {Vec2(478.8, 491.8)};
  obs[0].marker_indices = {0};
  obs[0].markers_expected = 1;
  const std::string path = (std::filesystem::temp_directory_path() / "evar_detections_marker_test.json").string();
  imaging::write_detections_json(path, "view0.png", 768, 768, obs);
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& s = j.at("stents").at(0);
  EXPECT_EQ(s.at("status"), "not observed");
  EXPECT_DOUBLE_EQ(s.at("markers_px")[0][0].get<double>(), 478.8);
  EXPECT_EQ(s.at("marker_indices")[0], 0);
  EXPECT_FALSE(s.contains("barycenter_px"));
  EXPECT_FALSE(s.contains("hull_px"));
  std::filesystem::remove(path);
}
