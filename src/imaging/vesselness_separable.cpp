// Frangi vesselness with separable sampled Gaussian-derivative kernels (OpenCV) and the 2D
// measure in closed form: the same measure as ITK's MultiScaleHessianBasedMeasureImageFilter
// + HessianToObjectnessMeasureImageFilter (vesselness.cpp), about 10× cheaper (no per-pixel
// generic eigen-solver, no pipeline images per scale, no thread pool).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "imaging/vesselness.hpp"

namespace evar::imaging {
namespace detail {

void check_vesselness_args(std::size_t pixel_count, int width, int height, double pitch_u_mm, double pitch_v_mm,
                           const VesselnessParams& params) {
  // Callers are the library's own detection code, which validates its input first; these
  // are invariants, reported as std::invalid_argument so that misuse is not silent.
  if (width <= 0 || height <= 0 || pixel_count != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("frangi_vesselness: buffer of " + std::to_string(pixel_count) +
                                " pixels does not match " + std::to_string(width) + " x " + std::to_string(height));
  if (!(pitch_u_mm > 0.0) || !(pitch_v_mm > 0.0) || !(params.sigma_min_mm > 0.0) ||
      params.sigma_max_mm < params.sigma_min_mm || params.sigma_steps < 1)
    throw std::invalid_argument("frangi_vesselness: pitch and scales must be positive and ordered");
}

double vesselness_sigma_mm(const VesselnessParams& params, int i) {
  if (params.sigma_steps < 2) return params.sigma_min_mm;
  const double step = std::log(params.sigma_max_mm / params.sigma_min_mm) / (params.sigma_steps - 1);
  return params.sigma_min_mm * std::exp(step * i);
}

}  // namespace detail

namespace {

// Correlation kernels (cv::sepFilter2D correlates) of the Gaussian of std `sigma_px` and
// of its first and second derivatives, sampled over ±ceil(4σ) and corrected so that their
// discrete moments are exact: Σk0 = 1; Σk1 = 0, Σt·k1 = 1; Σk2 = 0, Σt²·k2 = 2. Then a
// polynomial of degree ≤ 2 has exact derivatives whatever σ, and the remaining error is
// the sampling of the Gaussian (≲ 1e-3 relative for σ ≥ 0.6 px, Poisson summation).
struct Kernels {
  cv::Mat k0, k1, k2;
};

Kernels gaussian_kernels(double sigma_px) {
  const int r = std::max(1, static_cast<int>(std::ceil(4.0 * sigma_px)));
  Kernels k{cv::Mat(2 * r + 1, 1, CV_32F), cv::Mat(2 * r + 1, 1, CV_32F), cv::Mat(2 * r + 1, 1, CV_32F)};
  double m0 = 0.0, m2 = 0.0, m4 = 0.0;
  for (int t = -r; t <= r; ++t) {
    const double g = std::exp(-0.5 * t * t / (sigma_px * sigma_px));
    m0 += g;
    m2 += t * t * g;
    m4 += static_cast<double>(t) * t * t * t * g;
  }
  // k2 = a·t²·g − b·g with the two moment conditions above (a = 1/σ⁴, b = 1/σ² in the
  // continuum).
  const double a = 2.0 / (m4 - m2 * m2 / m0), b = a * m2 / m0;
  for (int t = -r; t <= r; ++t) {
    const double g = std::exp(-0.5 * t * t / (sigma_px * sigma_px));
    k.k0.at<float>(t + r) = static_cast<float>(g / m0);
    k.k1.at<float>(t + r) = static_cast<float>(t * g / m2);  // correlation: +t (d/dx of G*I)
    k.k2.at<float>(t + r) = static_cast<float>((a * t * t - b) * g);
  }
  return k;
}

}  // namespace

std::vector<float> frangi_vesselness(std::span<const float> pixels, int width, int height,
                                     double pitch_u_mm, double pitch_v_mm,
                                     const VesselnessParams& params) {
  detail::check_vesselness_args(pixels.size(), width, height, pitch_u_mm, pitch_v_mm, params);
  std::vector<float> out(pixels.size(), 0.0f);
  if (!(params.beta > 0.0)) return out;  // ITK: no blobness term possible -> measure 0
  const cv::Mat src(height, width, CV_32F, const_cast<float*>(pixels.data()));
  const float inv_2b2 = static_cast<float>(0.5 / (params.beta * params.beta));
  const bool structureness = params.gamma > 0.0;
  const float inv_2c2 = structureness ? static_cast<float>(0.5 / (params.gamma * params.gamma)) : 0.0f;
  cv::Mat huu, hvv, huv;
  for (int i = 0; i < params.sigma_steps; ++i) {
    const double s_mm = detail::vesselness_sigma_mm(params, i);
    const double su = s_mm / pitch_u_mm, sv = s_mm / pitch_v_mm;  // sigma in pixels per axis
    const Kernels ku = gaussian_kernels(su), kv = gaussian_kernels(sv);
    // sepFilter2D(kernelX along u, kernelY along v); border: replicate the edge pixels.
    cv::sepFilter2D(src, huu, CV_32F, ku.k2, kv.k0, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    cv::sepFilter2D(src, hvv, CV_32F, ku.k0, kv.k2, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    cv::sepFilter2D(src, huv, CV_32F, ku.k1, kv.k1, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    // σ²-normalisation in mm: σ_mm²·∂²/∂x_mm² = σ_u²·∂²/∂u² (and σ_u·σ_v for the cross term).
    const float nuu = static_cast<float>(su * su), nvv = static_cast<float>(sv * sv), nuv = static_cast<float>(su * sv);
    for (int v = 0; v < height; ++v) {
      const float* a_row = huu.ptr<float>(v);
      const float* c_row = hvv.ptr<float>(v);
      const float* b_row = huv.ptr<float>(v);
      float* o_row = out.data() + static_cast<std::size_t>(v) * width;
      for (int u = 0; u < width; ++u) {
        const float a = nuu * a_row[u], c = nvv * c_row[u], b = nuv * b_row[u];
        const float m = 0.5f * (a + c), d = std::sqrt(0.25f * (a - c) * (a - c) + b * b);
        // Eigenvalues m ± d sorted by magnitude: λ2 has the sign of m. A dark line needs
        // λ2 > 0 (intensity curves up across it).
        if (m <= 0.0f) continue;
        const float l2 = m + d, l1 = m - d;
        const float rb2 = (l1 * l1) / (l2 * l2);
        float measure = std::exp(-rb2 * inv_2b2);
        if (structureness) measure *= 1.0f - std::exp(-(l1 * l1 + l2 * l2) * inv_2c2);
        o_row[u] = std::max(o_row[u], measure);
      }
    }
  }
  return out;
}

}  // namespace evar::imaging
