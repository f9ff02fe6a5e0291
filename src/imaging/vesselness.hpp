#pragma once
// Multiscale Frangi vesselness of thin dark curvilinear structures (stent wires) in a 2D
// image. Two implementations of the same measure:
//  - frangi_vesselness: separable sampled Gaussian-derivative kernels (OpenCV) and the 2D
//    measure in closed form, single-threaded; the one detection uses (docs/PERFORMANCE.md:
//    ITK's filter alone took longer than the whole 200 ms budget on a 1024² view);
//  - frangi_vesselness_itk: ITK's MultiScaleHessianBasedMeasureImageFilter +
//    HessianToObjectnessMeasureImageFilter, the reference the fast one is tested against.
// This header sees only the standard library on purpose: ITK 5.2 bundles Eigen 3.3, so the
// ITK translation unit must not meet the project's Eigen 3.4.
#include <cstddef>
#include <span>
#include <vector>

namespace evar::imaging {

/// Scales and Frangi constants. Scales are Gaussian sigmas in mm *on the detector* (the
/// filters work in physical units with the pixel pitch as spacing), spread logarithmically:
/// sigma_i = sigma_min·(sigma_max/sigma_min)^(i/(steps−1)), sigma_min alone when steps = 1.
struct VesselnessParams {
  double sigma_min_mm = 0.2;
  double sigma_max_mm = 0.5;
  int sigma_steps = 3;
  double alpha = 0.5;  ///< Frangi's plate/line term; unused for 2D lines but kept as ITK's
  double beta = 0.5;   ///< blobness sensitivity (R_B = |λ1|/|λ2|)
  /// Structureness sensitivity c of the factor 1 − exp(−S²/2c²), S² = λ1² + λ2² of the
  /// σ²-normalised Hessian, in units of the input intensity; <= 0 drops the factor (as ITK).
  double gamma = 0.0;
};

/// Vesselness of a row-major image `pixels` (width × height, index u + width·v; read, not
/// copied), pixel
/// pitch `pitch_u_mm` × `pitch_v_mm`. Dark objects on a bright background respond (wires
/// are dark on the C-arm display). Output: one value in [0, 1] per pixel, same layout; 0
/// where the local Hessian is not that of a dark line (λ2 ≤ 0, |λ1| ≤ |λ2|). The Hessian at
/// scale σ is σ²-normalised (σ in mm, derivatives per mm), so the maximum over scales is
/// meaningful and independent of the pitch. Borders replicate the edge pixels.
/// Throws std::invalid_argument for a buffer that does not match width × height, or
/// non-positive or unordered pitch/scales.
std::vector<float> frangi_vesselness(std::span<const float> pixels, int width, int height,
                                     double pitch_u_mm, double pitch_v_mm,
                                     const VesselnessParams& params);

/// The same measure computed by ITK's filters (Deriche recursive Gaussian derivatives,
/// several work units). Same arguments, layout and exceptions as frangi_vesselness.
std::vector<float> frangi_vesselness_itk(std::span<const float> pixels, int width, int height,
                                         double pitch_u_mm, double pitch_v_mm,
                                         const VesselnessParams& params);

namespace detail {
/// Throws std::invalid_argument unless the buffer matches width × height and the pitch and
/// scales are positive and ordered (shared by both implementations).
void check_vesselness_args(std::size_t pixel_count, int width, int height, double pitch_u_mm, double pitch_v_mm,
                           const VesselnessParams& params);
/// Sigma of scale `i` (mm), logarithmic steps as ITK's SetSigmaStepMethodToLogarithmic.
double vesselness_sigma_mm(const VesselnessParams& params, int i);
}  // namespace detail

}  // namespace evar::imaging
