// Phantom benchmarks: a whole 20-stent case (bifurcated-20 seed 1: anatomy, lumen, fem
// deployment of 20 stents in parallel, rendering; the issue's < 10 s), its deployment
// alone, the lumen surface, and the fluoroscopy rendering of a 20-stent device
// (bifurcated-28-20 at its placed poses in the bifurcated-20 anatomy, patient background,
// 768² with 3×3 sub-rays, blur and noise). Run with --benchmark_repetitions=5 for medians.
#include <benchmark/benchmark.h>

#include "carm/carm_geometry.hpp"
#include "device/library.hpp"
#include "phantom/anatomy.hpp"
#include "phantom/background.hpp"
#include "phantom/config.hpp"
#include "phantom/deployment.hpp"
#include "phantom/generate.hpp"
#include "phantom/lumen_surface.hpp"
#include "phantom/placement.hpp"
#include "phantom/tree_domain.hpp"

using namespace evar;
using namespace evar::phantom;

namespace {

PhantomConfig bifurcated() { return load_config(preset_path(EVAR_DATA_DIR, "bifurcated-20"), "", 1); }

void BM_GenerateCaseBifurcated20(benchmark::State& state) {
  const PhantomConfig cfg = bifurcated();
  for (auto _ : state) benchmark::DoNotOptimize(generate_case(cfg));
}
BENCHMARK(BM_GenerateCaseBifurcated20)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

void BM_Deploy20Stents(benchmark::State& state) {
  const PhantomConfig cfg = bifurcated();
  const device::Device dev = device::load_device(cfg.device);
  const VesselTree tree = build_vessel_tree(cfg.anatomy);
  const DevicePlacement pl = place_device(dev, tree, cfg.placement, cfg.seed);
  const TreeDomain lumen(tree);
  for (auto _ : state) benchmark::DoNotOptimize(deploy_stents(dev, pl, lumen));
}
BENCHMARK(BM_Deploy20Stents)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

void BM_LumenSurface(benchmark::State& state) {
  const VesselTree tree = build_vessel_tree(bifurcated().anatomy);
  for (auto _ : state) benchmark::DoNotOptimize(lumen_surface(tree));
}
BENCHMARK(BM_LumenSurface)->Unit(benchmark::kMillisecond);

void BM_Render20StentView768(benchmark::State& state) {
  const PhantomConfig cfg = bifurcated();
  const device::Device dev = device::load_device(cfg.device);
  const VesselTree tree = build_vessel_tree(cfg.anatomy);
  const DevicePlacement pl = place_device(dev, tree, cfg.placement, cfg.seed);
  FluoroScene scene;
  Vec3 mean = Vec3::Zero();
  for (const device::Stent& s : dev.stents) {
    const RigidFrame& pose = pl.stents[static_cast<std::size_t>(s.index)].frame;
    WireObject w;
    w.radius_mm = 0.5 * dev.spec.wire.diameter_mm;
    for (const Vec3& q : s.path.sample(0.5)) w.points_mm.push_back(pose.to_world(q));
    scene.wires.push_back(w);
    for (const Vec3& m : s.markers_mm) scene.markers.push_back({pose.to_world(m), 0.5, mu::kGold});
    scene.fabric.push_back({pose.origin, pose.rotation.col(2), s.radius_mm, 0.5 * s.height_mm + 0.5, 0.1, mu::kPolyester});
    mean += pose.origin;
  }
  scene.background = patient_background(tree, cfg.background, cfg.seed);
  io::CarmParams carm = cfg.view.carm;
  carm.isocenter_mm = mean / static_cast<double>(dev.stents.size());
  const carm::Camera cam = carm::from_carm(carm, "bench");
  for (auto _ : state)
    benchmark::DoNotOptimize(render_fluoro(scene, cam, carm.width_px, carm.height_px, carm.pixel_pitch_mm, cfg.render, 1));
}
BENCHMARK(BM_Render20StentView768)->Unit(benchmark::kMillisecond);

}  // namespace
