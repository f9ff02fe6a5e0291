// The ring model (imaging/ring_fit.hpp) against the deployed truth's own wire: each stent's
// truth wire (truth.json points_mm, projected with the case camera) rasterised alone into a
// wire map, the ring fitted from the projected truth barycenter. That isolates what the
// model can represent from where the detector finds the rings: with no other wire, no
// noise and the right start, the fitted centre is off the projected barycenter only by the
// model's shape (a scaled, twisted, tilted, tapered, oval device ring) and the raster.
//
// Main-body rings (pressed round by the aorta or free in the sac) must come out within
// 1 px: the raster is a 3 px band (each wire point and its 4-neighbours) on which the
// truncated chamfer cost is zero, so every pose whose wire stays inside the band, up to its
// half-width of 1 px off, fits perfectly (measured: 0.03–0.72 px at 0.000 px²).
// Leg rings (pressed irregularly into the iliacs): the rigid model is up to 3–5 px off on
// them (printed; docs/imaging.md, "Open problems"), which is one reason the detector does not
// trust its leg fits. Deformed apex by apex (ring_deform.hpp) they must meet the issue's
// 1 px on average — the model the legs need, once they are placed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "carm/carm_geometry.hpp"
#include "device/device.hpp"
#include "imaging/context.hpp"
#include "imaging/ring_deform.hpp"
#include "imaging/ring_fit.hpp"
#include "imaging/separation.hpp"
#include "imaging/wire_map.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/mesh_io.hpp"
#include "support/phantom_cases.hpp"

using namespace evar;

namespace {

// The wire map of one truth stent alone: every projected wire point (8 per truth segment)
// and its 4-neighbours.
imaging::WireMap truth_wire_map(const carm::Camera& camera, const std::vector<Vec3>& points_mm, int width, int height) {
  imaging::WireMap map;
  map.width = width;
  map.height = height;
  map.roi_width = width;
  map.roi_height = height;
  map.wire.assign(static_cast<std::size_t>(width) * height, 0);
  for (std::size_t k = 0; k < points_mm.size(); ++k)
    for (int f = 0; f < 8; ++f) {
      const Vec3 X = points_mm[k] + (points_mm[(k + 1) % points_mm.size()] - points_mm[k]) * (f / 8.0);
      const Vec2 q = camera.project(X).pixel;
      const int u = static_cast<int>(std::lround(q.x())), v = static_cast<int>(std::lround(q.y()));
      for (const auto& [du, dv] : {std::pair{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        if (u + du >= 0 && v + dv >= 0 && u + du < width && v + dv < height)
          map.wire[static_cast<std::size_t>(u + du) + static_cast<std::size_t>(width) * (v + dv)] = 1;
    }
  return map;
}

class RingModelOnTruthWire : public ::testing::TestWithParam<test::PhantomCaseId> {};

TEST_P(RingModelOnTruthWire, MainRingsWithinAPixelLegRingsOnceDeformed) {
  const test::PhantomCaseId& id = GetParam();
  const io::CaseSpec spec = io::load_case(id.case_json());
  const device::Device device = device::build_device(io::read_device(spec.device_file));
  const carm::Camera camera = carm::from_view(spec.views.at(0), id.case_json() + ": views[0]");
  const io::TruthSpec truth = io::read_truth(*spec.truth_file);
  const Image2D image = io::read_image2d(spec.views[0].image);
  const Centerline centerline = io::read_centerline(*spec.centerline_file);
  const imaging::DetectionContext ctx =
      imaging::build_detection_context(device, centerline, camera, image.width, image.height);
  ASSERT_EQ(truth.stents.size(), ctx.stents.size());
  double main_worst = 0.0, leg_sum = 0.0, leg_worst = 0.0, deformed_sum = 0.0;
  int legs = 0;
  for (std::size_t i = 0; i < ctx.stents.size(); ++i) {
    const imaging::WireMap map = truth_wire_map(camera, truth.stents[i].points_mm, image.width, image.height);
    // This stent alone, on the centerline line nearest its truth barycenter.
    imaging::DetectionContext one = ctx;
    one.stents = {ctx.stents[i]};
    one.stents[0].branch = 0;
    one.branches = {{"alone", {0}}};
    const Vec2 truth_px = camera.project(truth.stents[i].barycenter_mm).pixel;
    imaging::StentRegion start;
    start.center_px = truth_px;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < ctx.paths.size(); ++p)
      for (const Vec2& q : ctx.paths[p].points_px)
        if ((q - truth_px).squaredNorm() < nearest) {
          nearest = (q - truth_px).squaredNorm();
          start.path = static_cast<int>(p);
        }
    const imaging::RingFit fit = imaging::fit_rings(map, one, {start}, 1.5).at(0);
    ASSERT_TRUE(fit.fitted) << "stent " << i << ": " << fit.reason;
    const double error = (fit.center_px - truth_px).norm();
    const bool main = device.stents[i].branch == "main";
    std::vector<Vec2> wire;
    for (std::size_t g = 0; g < map.wire.size(); ++g)
      if (map.wire[g]) wire.emplace_back(static_cast<double>(g % static_cast<std::size_t>(image.width)), static_cast<double>(g / static_cast<std::size_t>(image.width)));
    const imaging::DeformedRing def = imaging::deform_ring(fit, ctx.projection, wire);
    ASSERT_TRUE(def.deformed) << "stent " << i << ": " << def.apices << " apices found";
    const double deformed_error = (def.centroid_px - truth_px).norm();
    std::printf("  %s stent %zu (%s): centre %.2f px off at %.3f px²; deformed %.2f px off (%d points, rms %.2f / %.2f px)\n",
                id.name().c_str(), i, main ? "main" : "leg", error, fit.cost, deformed_error, def.apices, def.forward_rms_px,
                def.reverse_rms_px);
    if (main) {
      main_worst = std::max(main_worst, error);
      EXPECT_LE(error, 1.0) << "stent " << i;
    } else {
      ++legs;
      leg_sum += error;
      leg_worst = std::max(leg_worst, error);
      deformed_sum += deformed_error;
    }
  }
  std::printf("| %-16s | main worst %.2f px | legs mean %.2f, worst %.2f px; deformed mean %.2f px (%d) |\n",
              id.name().c_str(), main_worst, legs ? leg_sum / legs : 0.0, leg_worst, legs ? deformed_sum / legs : 0.0, legs);
  // Deformed apex by apex, the leg rings meet the 1 px mean on their own wire.
  if (legs > 0) EXPECT_LE(deformed_sum / legs, 1.0);
}

// Seed 1 of every preset: round main rings (tube, fenestrated), a main body across a sac
// (oblique) and the bifurcated presets' legs.
std::vector<test::PhantomCaseId> first_seeds() {
  std::vector<test::PhantomCaseId> out;
  for (const test::PhantomCaseId& id : test::phantom_cases())
    if (id.seed == test::phantom_cases().front().seed) out.push_back(id);
  return out;
}

INSTANTIATE_TEST_SUITE_P(PhantomCases, RingModelOnTruthWire, ::testing::ValuesIn(first_seeds()), test::PhantomCaseName());

}  // namespace
