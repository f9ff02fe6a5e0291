// Speed of detect_stents (target < 200 ms for a 1024 × 1024 view, docs/PERFORMANCE.md).
//
// BM_DetectStents1024: a hand-drawn view with a hand-made context that has no projection,
// wire lengths or 3D path, so no ring models: it measures wire map + separation (+ measures)
// only, not the ring fit. A straight main body of 8 Z-rings (28 mm, 15 mm high, 6 peaks,
// 2 mm gaps) and 4 markers, at 5.5 px/mm (magnification 1.65, pitch 0.3 mm), with
// background variation and noise; the markers are given by position (assignment to
// expected markers included).
//
// BM_DetectStentsRendered1024 / BM_DetectStentsBifurcated20: views rendered by
// phantom::render_fluoro and contexts from build_detection_context (camera, device,
// centerline), i.e. the full path the CLI runs, ring fit included.
//
// BM_DetectStentsPhantomBifurcated20: a deployed phantom case (bifurcated-20 seed 1) as the
// CLI reads it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include <unistd.h>

#include "carm/carm_geometry.hpp"
#include "core/log.hpp"
#include "device/device.hpp"
#include "imaging/context.hpp"
#include "imaging/detection.hpp"
#include "imaging/vesselness.hpp"
#include "io/json_io.hpp"
#include "phantom/config.hpp"
#include "phantom/device_scene.hpp"
#include "phantom/fluoro.hpp"
#include "phantom/generate.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"

using namespace evar;
using namespace evar::imaging;

namespace {

constexpr int kSize = 1024;
constexpr double kPpm = 5.5, kPitch = 0.3, kWireMm = 0.35;
constexpr int kStents = 8, kPeaks = 6;
constexpr double kD = 28.0, kH = 15.0, kSpacing = 17.0;

// Darkens the disk of radius r around p (antialiased by the distance to its edge).
void splat(std::vector<float>& dark, const Vec2& p, double r, float value) {
  const int u0 = static_cast<int>(std::floor(p.x() - r - 1)), v0 = static_cast<int>(std::floor(p.y() - r - 1));
  for (int v = v0; v <= v0 + static_cast<int>(2 * r + 3); ++v)
    for (int u = u0; u <= u0 + static_cast<int>(2 * r + 3); ++u) {
      if (u < 0 || v < 0 || u >= kSize || v >= kSize) continue;
      const double cover = std::clamp(r + 0.5 - std::hypot(u - p.x(), v - p.y()), 0.0, 1.0);
      float& d = dark[static_cast<std::size_t>(u + kSize * v)];
      d = std::max(d, static_cast<float>(cover) * value);
    }
}

struct Fixture {
  Image2D view;
  DetectionContext ctx;
  Fixture() {
    std::vector<float> dark(static_cast<std::size_t>(kSize) * kSize, 0.0f);
    const double R = 0.5 * kD;
    for (int s = 0; s < kStents; ++s) {
      const Vec2 c(512.0, 120.0 + s * kSpacing * kPpm);
      auto apex = [&](int k) {
        const double th = 0.4 * s + k * M_PI / kPeaks;
        return Vec3(R * std::cos(th), R * std::sin(th), (k % 2 ? 0.5 : -0.5) * kH);
      };
      for (int k = 0; k < 2 * kPeaks; ++k) {
        const Vec3 a = apex(k), b = apex(k + 1);
        const int n = static_cast<int>((b - a).norm() / 0.05);
        for (int i = 0; i < n; ++i) {
          const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
          splat(dark, c + kPpm * Vec2(p.x(), p.z()), 0.5 * kWireMm * kPpm, 0.35f);
        }
      }
      if (s % 2 == 0) splat(dark, c + Vec2(0.3 * R * kPpm, 0.1 * kH * kPpm), 2.75, 0.6f);
    }
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.01);
    view.width = view.height = kSize;
    view.spacing_mm = Vec2(kPitch, kPitch);
    view.pixels.resize(dark.size());
    for (int v = 0; v < kSize; ++v)
      for (int u = 0; u < kSize; ++u) {
        const double bg = 30000.0 * (1.0 + 0.1 * std::sin(u / 150.0) * std::cos(v / 200.0));
        view.pixels[static_cast<std::size_t>(u + kSize * v)] =
            static_cast<float>(bg * (1.0 - dark[static_cast<std::size_t>(u + kSize * v)]) * (1.0 + noise(rng)));
      }
    ctx.image_width_px = ctx.image_height_px = kSize;
    ctx.wire_diameter_mm = kWireMm;
    ProjectedPath path;
    for (int v = -20; v <= kSize + 20; v += 2) {
      path.points_px.emplace_back(512.0, v);
      path.arc_mm.push_back((v + 20) / kPpm);
      path.px_per_mm.push_back(kPpm);
    }
    ctx.paths.push_back(path);
    ctx.branches.push_back({"main", {}});
    for (int s = 0; s < kStents; ++s) {
      ExpectedStent e;
      e.position_mm = 10.0 + kSpacing * s;
      e.height_mm = kH;
      e.diameter_mm = kD;
      e.markers = s % 2 == 0 ? 1 : 0;
      // Where the fixture splats it: 0.3 R across the axis, 0.1 H along it (clock acos 0.3).
      if (e.markers) e.marker_positions_mm = {Vec3(0.3 * R, R * std::sqrt(1.0 - 0.09), 0.1 * kH)};
      ctx.stents.push_back(e);
      ctx.branches[0].stents.push_back(s);
    }
  }
};

void BM_DetectStents1024(benchmark::State& state) {
  static const Fixture f;
  if (std::getenv("EVAR_BENCH_VERBOSE")) log::set_level(log::Level::Debug);
  int observed = 0;
  for (auto _ : state) {
    const auto obs = detect_stents(f.view, f.ctx);
    observed = 0;
    for (const auto& o : obs) observed += o.observed;
    benchmark::DoNotOptimize(observed);
  }
  state.counters["observed"] = observed;
}
BENCHMARK(BM_DetectStents1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// A deployed case, the phantom's: `preset` at `seed` generated (the fem deployment in its
// lumen, its C-arm view: 768² at 0.388 mm), written as `evardeploy phantom` writes it and
// read back as `evardeploy detect` and the phantom-case tests read it — the detector's
// real workload (crowded, bent and pressed rings; the refits), where the rendered views
// above are undeployed devices.
struct PhantomFixture {
  Image2D view;
  DetectionContext ctx;
  int stents = 0, observed = 0;

  PhantomFixture(const std::string& preset, std::uint64_t seed) {
    const phantom::PhantomCase c =
        phantom::generate_case(phantom::load_config(phantom::preset_path(EVAR_DATA_DIR, preset), "", seed));
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("evar-bench-" + preset + "-s" + std::to_string(seed) + "-" + std::to_string(::getpid()));
    phantom::write_case_folder(c, dir.string());
    const io::CaseSpec spec = io::load_case((dir / "case.json").string());
    const device::Device dev = device::build_device(io::read_device(spec.device_file));
    stents = static_cast<int>(dev.stents.size());
    const carm::Camera cam = carm::from_view(spec.views.at(0), "bench case views[0]");
    view = io::read_image2d(spec.views[0].image);
    view.spacing_mm = Vec2::Constant(spec.views[0].pixel_pitch_mm.value());
    ctx = build_detection_context(dev, io::read_centerline(*spec.centerline_file), cam, view.width, view.height,
                                  "bench " + preset);
    std::filesystem::remove_all(dir);
    for (const auto& o : detect_stents(view, ctx)) observed += o.observed;
  }
};

// bifurcated-20 seed 1 (the phantom-case suite's bifurcated_20_s1: 7 of 20 observed).
void BM_DetectStentsPhantomBifurcated20(benchmark::State& state) {
  if (std::getenv("EVAR_BENCH_VERBOSE")) log::set_level(log::Level::Debug);
  static const PhantomFixture f("bifurcated-20", 1);
  state.counters["observed"] = f.observed;
  state.counters["stents"] = f.stents;
  for (auto _ : state) {
    const auto obs = detect_stents(f.view, f.ctx);
    benchmark::DoNotOptimize(obs.data());
  }
}
BENCHMARK(BM_DetectStentsPhantomBifurcated20)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

namespace {

// A built-in device, unloaded, laid straight along the patient's axis (its +z, proximal ->
// distal, to the feet; +x to the patient's right) with its middle at the isocenter, rendered
// at 3000 photons/px (Poisson) through a 320 × 220 mm water abdomen by phantom::default_carm()
// with a 1024² detector at its 0.388 mm pitch (a 40 cm panel; 4.96 px/mm at the isocenter,
// a 206 mm field: the 170 mm bifurcated device fits).
struct RenderedFixture {
  Image2D view;
  DetectionContext ctx;
  int stents = 0, observed = 0;  ///< device stents; observed by one detect_stents run (before timing)

  RenderedFixture(const std::string& device_name, int size_px, double primary_deg, double secondary_deg,
                  std::uint64_t seed) {
    const device::Device dev =
        device::build_device(io::read_device(std::string(EVAR_DATA_DIR) + "/devices/" + device_name + ".json"));
    stents = static_cast<int>(dev.stents.size());
    Mat3 R = Mat3::Zero();  // device -> world (LPS), det +1
    R(0, 0) = -1.0;
    R(1, 1) = 1.0;
    R(2, 2) = -1.0;
    const auto& br = dev.spec.branches;
    double zmax = 0.0;
    for (const auto& b : br) zmax = std::max({zmax, b.start_mm.z(), b.end_mm.z()});
    const Vec3 offset = -(R * Vec3(0.0, 0.0, 0.5 * zmax));
    auto world = [&](const Vec3& x) { return Vec3(offset + R * x); };

    const phantom::FluoroScene scene = phantom::unloaded_device_scene(dev, R, offset);

    io::CarmParams carm = phantom::default_carm();
    carm.width_px = carm.height_px = size_px;
    carm.isocenter_mm = Vec3::Zero();
    carm.primary_angle_deg = primary_deg;
    carm.secondary_angle_deg = secondary_deg;
    const carm::Camera cam = carm::from_carm(carm, "bench view");
    phantom::RenderParams rp;
    rp.photons_per_pixel = 3000.0;
    rp.focal_blur_sigma_px = rp.detector_blur_sigma_px = 0.5;
    view = phantom::render_fluoro(scene, cam, size_px, size_px, carm.pixel_pitch_mm, rp, seed);
    view.spacing_mm = Vec2(carm.pixel_pitch_mm, carm.pixel_pitch_mm);

    // The lumen centerline, 1 mm steps, 30 mm beyond the device at both ends: the main
    // branch (15 mm radius) and, for a bifurcated device, one path per leg that goes on
    // from the main branch's end along the leg (10 mm radius).
    Centerline cl;
    auto extend = [&](CenterlinePath& path, const Vec3& to, double radius_mm) {
      const Vec3 from = path.points.empty() ? to : path.points.back();
      const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm())));
      for (int i = path.points.empty() ? n : 1; i <= n; ++i) {
        path.points.push_back(from + (to - from) * (static_cast<double>(i) / n));
        path.radius_mm.push_back(radius_mm);
      }
    };
    auto beyond = [&](const io::BranchSpec& b, double mm, bool end) {
      const Vec3 dir = (b.end_mm - b.start_mm).normalized();
      return world(end ? Vec3(b.end_mm + mm * dir) : Vec3(b.start_mm - mm * dir));
    };
    for (std::size_t leg = br.size() == 1 ? 0 : 1; leg < br.size(); ++leg) {
      CenterlinePath path;
      extend(path, beyond(br[0], 30.0, false), 15.0);
      if (leg == 0) {
        extend(path, beyond(br[0], 30.0, true), 15.0);
      } else {
        extend(path, world(br[0].end_mm), 15.0);
        extend(path, world(br[leg].start_mm), 10.0);
        extend(path, beyond(br[leg], 30.0, true), 10.0);
      }
      cl.paths.push_back(std::move(path));
    }
    ctx = build_detection_context(dev, cl, cam, size_px, size_px, "bench " + device_name);
    ctx.marker_diameter_mm = 1.0;  // the rendered gold balls
    for (const auto& o : detect_stents(view, ctx)) observed += o.observed;
  }
};

// Times detect_stents on `f`; `all_observed`: skips with an error unless the fixture's
// untimed run observed every stent.
void run_rendered(benchmark::State& state, const RenderedFixture& f, bool all_observed) {
  if (std::getenv("EVAR_BENCH_VERBOSE")) log::set_level(log::Level::Debug);
  state.counters["observed"] = f.observed;
  state.counters["stents"] = f.stents;
  if (all_observed && f.observed != f.stents) {
    state.SkipWithError(("expected all " + std::to_string(f.stents) + " stents observed, found " +
                         std::to_string(f.observed)).c_str());
    return;
  }
  for (auto _ : state) {
    const auto obs = detect_stents(f.view, f.ctx);
    benchmark::DoNotOptimize(obs.data());
  }
}

// tube-26 (8 Z-rings, 6 peaks) near AP (LAO -2 CRAN 3, as test_rendered_views' TubeNearAp seed 1).
void BM_DetectStentsRendered1024(benchmark::State& state) {
  static const RenderedFixture f("tube-26", 1024, -2.0, 3.0, 1);
  run_rendered(state, f, true);
}
BENCHMARK(BM_DetectStentsRendered1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// bifurcated-28-20 (20 M-rings on main + 2 legs) near AP (LAO 2 CAUD 2, test_rendered_views'
// DISABLED_Bifurcated20 first view): not every stent is observed yet (docs/imaging.md).
void BM_DetectStentsBifurcated20(benchmark::State& state) {
  static const RenderedFixture f("bifurcated-28-20", 1024, 2.0, -2.0, 1);
  run_rendered(state, f, false);
}
BENCHMARK(BM_DetectStentsBifurcated20)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

namespace {

// The Frangi measure alone on the fixture's band ROI (213 × 1024 px, its 3 scales): the
// separable implementation detection uses against ITK's filters (the reference).
template <bool kItk>
void BM_FrangiRoi213x1024(benchmark::State& state) {
  static const Fixture f;
  const int u0 = 405, w = 213, h = kSize;
  std::vector<float> roi(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      roi[static_cast<std::size_t>(u + w * v)] = f.view.pixels[static_cast<std::size_t>(u0 + u + kSize * v)] / 30000.0f;
  VesselnessParams p;
  p.sigma_min_mm = 0.35 * kWireMm * kPpm * kPitch;
  p.sigma_max_mm = 0.7 * kWireMm * kPpm * kPitch;
  p.gamma = 0.04;
  for (auto _ : state) {
    auto out = kItk ? frangi_vesselness_itk(roi, w, h, kPitch, kPitch, p) : frangi_vesselness(roi, w, h, kPitch, kPitch, p);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FrangiRoi213x1024<false>)->Name("BM_FrangiSeparableRoi213x1024")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_FrangiRoi213x1024<true>)->Name("BM_FrangiItkRoi213x1024")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
