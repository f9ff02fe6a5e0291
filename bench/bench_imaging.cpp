// Speed of detect_stents on a 1024 × 1024 view (target < 200 ms, docs/PERFORMANCE.md):
// a straight main body of 8 Z-rings (28 mm, 15 mm high, 6 peaks, 2 mm gaps) and 4 markers,
// at 5.5 px/mm (magnification 1.65, pitch 0.3 mm), with background variation and noise;
// the markers are given by position (assignment to expected markers included).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/log.hpp"
#include "imaging/detection.hpp"
#include "imaging/vesselness.hpp"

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
