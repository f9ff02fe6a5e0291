#include <gtest/gtest.h>

#include <cmath>

#include "imaging/vesselness.hpp"
#include "synthetic.hpp"

using namespace evar::imaging;

using Frangi = std::vector<float> (*)(std::span<const float>, int, int, double, double, const VesselnessParams&);

namespace {
// A vertical Gaussian line of std `s_mm` (physical) through u = u0, dark (sign -1) or
// bright (+1), on a unit background; pitch `pitch_mm`.
std::vector<float> line_image(int w, int h, double pitch_mm, double u0, double s_mm, double sign) {
  std::vector<float> img(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double x = (u - u0) * pitch_mm;
      img[static_cast<std::size_t>(u + w * v)] = static_cast<float>(1.0 + sign * 0.3 * std::exp(-0.5 * x * x / (s_mm * s_mm)));
    }
  return img;
}

// Both implementations must pass the behavioural tests below.
class BothVesselness : public ::testing::TestWithParam<Frangi> {};
INSTANTIATE_TEST_SUITE_P(Implementations, BothVesselness, ::testing::Values(&frangi_vesselness, &frangi_vesselness_itk),
                         [](const auto& info) { return info.index == 0 ? std::string("Separable") : std::string("Itk"); });

// Analytic measure of the Gaussian line 1 − c·exp(−x²/2s²) at distance x_mm across it: blurred
// by G_σ it is 1 − c·(s/S)·exp(−x²/2S²), S² = s² + σ²; its σ²-normalised Hessian has
// λ1 = 0 along the line and λ2 = σ²·c·s/S³·(1 − x²/S²)·exp(−x²/2S²) across it, so the measure
// is 1 − exp(−λ2²/2γ²) where λ2 > 0 (R_B = 0), maximised over the scales.
double analytic_line_measure(double x_mm, double c, double s_mm, const VesselnessParams& p) {
  double best = 0.0;
  for (int i = 0; i < p.sigma_steps; ++i) {
    const double sg = detail::vesselness_sigma_mm(p, i), S2 = s_mm * s_mm + sg * sg;
    const double l2 = sg * sg * c * s_mm / (S2 * std::sqrt(S2)) * (1.0 - x_mm * x_mm / S2) * std::exp(-0.5 * x_mm * x_mm / S2);
    if (l2 > 0.0) best = std::max(best, 1.0 - std::exp(-0.5 * l2 * l2 / (p.gamma * p.gamma)));
  }
  return best;
}
}  // namespace

TEST_P(BothVesselness, RespondsToDarkLinesOnlyAndPeaksOnTheLine) {
  const Frangi frangi = GetParam();
  const int w = 64, h = 48;
  VesselnessParams p;
  p.sigma_min_mm = 0.15;
  p.sigma_max_mm = 0.45;
  p.gamma = 0.02;
  const auto dark = frangi(line_image(w, h, 0.3, 32, 0.25, -1), w, h, 0.3, 0.3, p);
  const auto bright = frangi(line_image(w, h, 0.3, 32, 0.25, +1), w, h, 0.3, 0.3, p);
  const int v = h / 2;
  const float on = dark[static_cast<std::size_t>(32 + w * v)];
  EXPECT_GT(on, 0.5f);  // a clean line with contrast ≫ gamma is near the measure's maximum 1
  // 3 sigma_max away (4.5 px) the line's curvature has changed sign: no response.
  EXPECT_LT(dark[static_cast<std::size_t>(32 + 5 + w * v)], 0.05f * on);
  for (int u = 0; u < w; ++u) EXPECT_LE(dark[static_cast<std::size_t>(u + w * v)], on + 1e-6f);
  EXPECT_EQ(bright[static_cast<std::size_t>(32 + w * v)], 0.0f);  // BrightObject false
}

TEST_P(BothVesselness, ScalesAreInMillimetresWhateverThePitch) {
  const Frangi frangi = GetParam();
  // The same physical line imaged at 0.2 and 0.4 mm pitch: with sigmas in mm the response
  // on the line is the same (scale normalisation) up to discretisation (~10 %).
  VesselnessParams p;
  p.sigma_min_mm = 0.2;
  p.sigma_max_mm = 0.6;
  p.gamma = 0.02;
  const auto fine = frangi(line_image(128, 64, 0.2, 64, 0.3, -1), 128, 64, 0.2, 0.2, p);
  const auto coarse = frangi(line_image(64, 32, 0.4, 32, 0.3, -1), 64, 32, 0.4, 0.4, p);
  const float a = fine[static_cast<std::size_t>(64 + 128 * 32)], b = coarse[static_cast<std::size_t>(32 + 64 * 16)];
  EXPECT_GT(a, 0.3f);
  EXPECT_NEAR(a, b, 0.1 * a);
}

TEST_P(BothVesselness, MatchesTheAnalyticMeasureOfAGaussianLine) {
  // Fine pitch (0.1 mm: s = 2.5 px, σ ≥ 1.5 px) so that sampling is not the question, and
  // γ below the line's λ2 so that the measure is not saturated at 1.
  const Frangi frangi = GetParam();
  const int w = 128, h = 48;
  const double pitch = 0.1, c = 0.3, s = 0.25;
  VesselnessParams p;
  p.sigma_min_mm = 0.15;
  p.sigma_max_mm = 0.45;
  p.gamma = 0.1;
  const auto out = frangi(line_image(w, h, pitch, 64, s, -1), w, h, pitch, pitch, p);
  for (int du = 0; du <= 4; ++du) {
    const double truth = analytic_line_measure(du * pitch, c, s, p);
    // The kernels are cut at ±4σ (separable: moments corrected to be exact on quadratics;
    // ITK: Deriche's 4th-order recursive fit, ~1e-3 of the kernel peak): on a Gaussian
    // profile what is left is the tail of t⁴·g beyond 4σ, 1.2 % of its moment, which moves
    // λ2 by less than that; the measure 1 − exp(−q), q ≈ 0.6, moves by 2q·e^(−q) ≈ 0.7 times
    // as much. 2 % of the measure covers both.
    EXPECT_NEAR(out[static_cast<std::size_t>(64 + du + w * (h / 2))], truth, 0.02 * truth + 1e-6) << "du = " << du;
  }
}

TEST(Vesselness, SeparableAgreesWithItkOnARenderedRing) {
  // A tilted Z-ring drawn like the detection tests' views (1.75 px antialiased wire, 1 %
  // noise), background-normalised, at the scales detection uses (0.35 w .. 0.7 w, σ 0.6 to
  // 1.2 px) and its γ.
  using namespace evar::imaging::test;
  Scene sc;
  sc.width = sc.height = 200;
  DrawnStent ring;
  ring.center_px = evar::Vec2(100, 100);
  ring.axis_px = evar::Vec2(0.6, 0.8);
  ring.tilt_rad = 0.4;
  ring.phase_rad = 0.3;
  sc.stents.push_back(ring);
  const auto img = render(sc);
  std::vector<float> x(img.pixels.size());
  for (int v = 0; v < sc.height; ++v)
    for (int u = 0; u < sc.width; ++u)
      x[static_cast<std::size_t>(u + sc.width * v)] = static_cast<float>(
          img.at(u, v) / (30000.0 * (1.0 + 0.1 * std::sin(u / 90.0) * std::cos(v / 120.0))));
  VesselnessParams p;
  p.sigma_min_mm = 0.6 * sc.pitch_mm;
  p.sigma_max_mm = 1.2 * sc.pitch_mm;
  p.gamma = 0.04;
  const auto a = frangi_vesselness(x, sc.width, sc.height, sc.pitch_mm, sc.pitch_mm, p);
  const auto b = frangi_vesselness_itk(x, sc.width, sc.height, sc.pitch_mm, sc.pitch_mm, p);
  double sum = 0.0;
  int responding = 0, in_a = 0, in_b = 0, in_both = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > 0.05f || b[i] > 0.05f) {
      sum += std::abs(a[i] - b[i]);
      ++responding;
    }
    const bool wa = a[i] > 0.3f, wb = b[i] > 0.3f;
    in_a += wa;
    in_b += wb;
    in_both += wa && wb;
  }
  ASSERT_GT(in_a, 1000);  // the ring's wire (~1500 px of wire) responds
  // At σ ≈ 0.6 px the two depart differently from the continuous Gaussian derivative
  // (sampled kernels: aliasing ~exp(−2π²σ²) ≈ 0.1 %; Deriche's fit ≲ 1 %): Hessians agree
  // to ~1 %, and the measure, whose slope in λ is at most ~0.9/λ, to ~0.01 on average.
  EXPECT_LT(sum / responding, 0.01);
  // A pixel can change side of a threshold only where the measure is within that error of
  // it; across a 1.75 px wire the measure climbs from 0 to ~1 within a pixel, so ≤ 1 % of
  // the wire pixels do.
  EXPECT_GE(in_both, 0.99 * std::max(in_a, in_b));
}
