// detect_stents on views rendered by the phantom module's X-ray renderer (Beer–Lambert
// through wire capsules, gold marker balls and graft fabric, focal-spot and detector blur,
// Poisson noise, perspective C-arm) of the built-in devices, unloaded, laid straight along
// the patient's axis. Until the phantom's deployed cases exist, this is the verification
// with perspective and realistic noise; the figures are printed for docs/imaging.md.
//
// Truth projected barycenter and diameters: cases/projected_truth.hpp (the same geometric
// definition as the measurement).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "carm/carm_geometry.hpp"
#include "device/device.hpp"
#include "imaging/context.hpp"
#include "imaging/detection.hpp"
#include "imaging/measure.hpp"
#include "io/json_io.hpp"
#include "phantom/config.hpp"
#include "phantom/device_scene.hpp"
#include "phantom/fluoro.hpp"

#include "cases/projected_truth.hpp"

using namespace evar;

namespace {

struct View {
  std::string device;
  double primary_deg = 0.0, secondary_deg = 0.0;
  double photons = 3000.0, blur_px = 0.5;
  std::uint64_t seed = 1;
};

struct Figures {
  int stents = 0, observed = 0, markers = 0, markers_found = 0, markers_false = 0;
  double bary_mean_px = 0.0, bary_max_px = 0.0, diam_max_rel = 0.0;
  std::string statuses;
};

Figures run_view(const View& vw) {
  const device::Device dev =
      device::build_device(io::read_device(std::string(EVAR_DATA_DIR) + "/devices/" + vw.device + ".json"));
  // Device frame -> world (LPS): the device's +z (proximal -> distal) runs to the feet,
  // its +x to the patient's right; a rotation (det +1). The isocenter at the device's middle.
  Mat3 R = Mat3::Zero();
  R(0, 0) = -1.0;
  R(1, 1) = 1.0;
  R(2, 2) = -1.0;
  double zmax = 0.0;
  for (const auto& b : dev.spec.branches) zmax = std::max({zmax, b.start_mm.z(), b.end_mm.z()});
  const Vec3 iso(0.0, 0.0, 0.0);
  const Vec3 offset = iso - R * Vec3(0, 0, 0.5 * zmax);
  auto world = [&](const Vec3& x) { return Vec3(offset + R * x); };

  const phantom::FluoroScene scene = phantom::unloaded_device_scene(dev, R, offset);

  io::CarmParams carm = phantom::default_carm();
  carm.isocenter_mm = iso;
  carm.primary_angle_deg = vw.primary_deg;
  carm.secondary_angle_deg = vw.secondary_deg;
  const carm::Camera cam = carm::from_carm(carm, "test view");
  phantom::RenderParams rp;
  rp.photons_per_pixel = vw.photons;
  rp.focal_blur_sigma_px = rp.detector_blur_sigma_px = vw.blur_px;
  Image2D img = phantom::render_fluoro(scene, cam, carm.width_px, carm.height_px, carm.pixel_pitch_mm, rp, vw.seed);
  img.spacing_mm = Vec2(carm.pixel_pitch_mm, carm.pixel_pitch_mm);

  // The lumen centerline: along each branch chain (main, then each other branch), 1 mm steps.
  Centerline cl;
  const auto& br = dev.spec.branches;
  auto add_segment = [&](CenterlinePath& path, const Vec3& a, const Vec3& b, double radius) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    for (int i = path.points.empty() ? 0 : 1; i <= n; ++i) {
      path.points.push_back(world(a + (b - a) * (static_cast<double>(i) / n)));
      path.radius_mm.push_back(radius);
    }
  };
  const Vec3 above = br[0].start_mm - 30.0 * (br[0].end_mm - br[0].start_mm).normalized();
  for (std::size_t b = br.size() == 1 ? 0 : 1; b < br.size(); ++b) {
    CenterlinePath path;
    add_segment(path, above, br[0].end_mm, 14.0);
    if (b > 0) {
      add_segment(path, br[0].end_mm, br[b].start_mm, 10.0);
      add_segment(path, br[b].start_mm, br[b].end_mm + 30.0 * (br[b].end_mm - br[b].start_mm).normalized(), 10.0);
    } else {
      add_segment(path, br[0].end_mm, br[0].end_mm + 30.0 * (br[0].end_mm - br[0].start_mm).normalized(), 14.0);
    }
    cl.paths.push_back(path);
  }
  imaging::DetectionContext ctx = imaging::build_detection_context(dev, cl, cam, carm.width_px, carm.height_px);
  ctx.marker_diameter_mm = 1.0;
  const imaging::DetectionParams params;
  const auto obs = imaging::detect_stents(img, ctx, params);

  Figures f;
  f.stents = static_cast<int>(obs.size());
  int nb = 0;
  for (std::size_t i = 0; i < dev.stents.size(); ++i) {
    const auto& o = obs[i];
    EXPECT_EQ(o.stent_index, static_cast<int>(i));
    if (!o.observed) {
      f.statuses += " [" + std::to_string(i) + ": " + o.reason + "]";
      continue;
    }
    ++f.observed;
    const auto& st = dev.stents[i];
    std::vector<Vec3> wire_world;
    for (const Vec3& p : device::wire_in_device(st, 0.2)) wire_world.push_back(world(p));
    const test::ProjectedStentTruth t = test::project_stent_truth(cam, wire_world, world(st.frame.origin),
                                                                  R * st.frame.rotation.col(2), params.end_band_fraction);
    const double e = (o.barycenter_px - t.barycenter_px).norm();
    f.bary_mean_px += e;
    f.bary_max_px = std::max(f.bary_max_px, e);
    ++nb;
    for (const bool distal : {false, true}) {
      const double dt = distal ? t.distal_px : t.proximal_px;
      const double dm = distal ? o.distal_diameter_px : o.proximal_diameter_px;
      f.diam_max_rel = std::max(f.diam_max_rel, std::abs(dm - dt) / dt);
    }
  }
  if (nb) f.bary_mean_px /= nb;
  for (const auto& m : scene.markers) {
    ++f.markers;
    const Vec2 p = cam.project(m.center_mm).pixel;
    double best = 1e9;
    for (const auto& o : obs)
      for (const Vec2& q : o.markers_px) best = std::min(best, (q - p).norm());
    f.markers_found += best <= 1.0;
  }
  // A detection farther than 1 px from every truth marker is a false one.
  for (const auto& o : obs)
    for (const Vec2& q : o.markers_px) {
      double best = 1e9;
      for (const auto& m : scene.markers) best = std::min(best, (cam.project(m.center_mm).pixel - q).norm());
      f.markers_false += best > 1.0;
    }
  std::printf("%-18s LAO %5.1f CRAN %5.1f photons %5.0f seed %llu: %d/%d observed, barycenter mean %.2f max %.2f px, "
              "diameters max %.2f %%, markers %d/%d within 1 px, %d false%s\n",
              vw.device.c_str(), vw.primary_deg, vw.secondary_deg, vw.photons, static_cast<unsigned long long>(vw.seed),
              f.observed, f.stents, f.bary_mean_px, f.bary_max_px, 100.0 * f.diam_max_rel, f.markers_found, f.markers,
              f.markers_false, f.statuses.c_str());
  std::fflush(stdout);
  return f;
}

// The acceptance figures: every stent with its index, barycenter ≤ 1 px mean,
// apparent diameters within 3 %, ≥ 95 % of the markers within 1 px.
void expect_accepted(const View& v) {
  const Figures f = run_view(v);
  EXPECT_EQ(f.observed, f.stents) << f.statuses;
  EXPECT_LE(f.bary_mean_px, 1.0);
  EXPECT_LE(f.diam_max_rel, 0.03);
  if (f.markers > 0) EXPECT_GE(f.markers_found, 0.95 * f.markers);
  EXPECT_EQ(f.markers_false, 0);
}

}  // namespace

TEST(RenderedViews, TubeNearAp) {
  for (std::uint64_t seed : {1u, 2u}) expect_accepted({"tube-26", 5.0 * seed - 7.0, 3.0, 3000.0, 0.5, seed});
}
TEST(RenderedViews, FenestratedNearAp) {
  for (std::uint64_t seed : {1u, 2u}) expect_accepted({"fenestrated-28", 4.0 * seed - 6.0, 4.0, 3000.0, 0.5, seed});
}
// Oblique (RAO 25 CRAN 12: the rings' axes 7–16° out of the detector plane, their apex
// circles ellipses up to 38 px tall): the same acceptance figures.
TEST(RenderedViews, FenestratedObliqueIsAccepted) { expect_accepted({"fenestrated-28", -25.0, 12.0, 3000.0, 0.5, 2}); }
// Low dose (150 photons/px, blur 0.9 px): the same acceptance figures since session 7, the
// loose fits measured by their deformed models (before: 1.08 / 1.83 px, 3.65 %, with the
// hull of the loose fits that did not span their wire; now 0.38 / 0.55 px, 1.76 %). Two
// markers overlap in this view (4.6 px apart).
TEST(RenderedViews, FenestratedLowDoseIsAccepted) { expect_accepted({"fenestrated-28", -4.0, 2.0, 150.0, 0.9, 4}); }

// KNOWN TO FAIL (docs/imaging.md, "Open problems"): the bifurcated device, whose legs lie
// side by side and whose 168 mm do not fit the 155 mm field of view at this magnification:
// 0–1 of 20 stents observed (ambiguous fit, rings merging in projection, legs touching),
// none of them wrong (0 false markers, barycenter ≤ 0.4 px). Run with
// --gtest_also_run_disabled_tests to reproduce the figures.
TEST(RenderedViews, DISABLED_Bifurcated20) {
  for (const View& v : {View{"bifurcated-28-20", 2.0, -2.0, 3000.0, 0.5, 1}, View{"bifurcated-28-20", -2.0, -2.0, 3000.0, 0.5, 2},
                        View{"bifurcated-28-20", 30.0, 15.0, 3000.0, 0.5, 1}, View{"bifurcated-28-20", 5.0, -3.0, 150.0, 0.9, 3}}) {
    const Figures f = run_view(v);
    EXPECT_EQ(f.observed, f.stents) << f.statuses;
    EXPECT_LE(f.bary_max_px, 3.0);
  }
}
