#pragma once
// Fluoroscopy rendering for one C-arm view: Beer–Lambert transmission
//   I = I0 · exp(−Σ μ_i · ℓ_i)
// with ℓ_i the exact chord of the pixel's ray through each object (wire capsules, marker
// balls, fabric shells, patient background solids), then focal-spot/detector blur and
// Poisson noise. Attenuation coefficients are linear (1/mm) at an effective energy of about
// 60 keV (NIST XCOM mass attenuation × density; values in docs/phantom.md). Deterministic
// from the seed.
#include <cstdint>
#include <vector>

#include "carm/camera.hpp"
#include "core/image.hpp"
#include "core/types.hpp"

namespace evar::phantom {

/// Linear attenuation coefficients (1/mm) at ~60 keV.
namespace mu {
inline constexpr double kWater = 0.0206;      ///< soft tissue / blood
inline constexpr double kCorticalBone = 0.060;
inline constexpr double kCancellousBone = 0.030;
inline constexpr double kAir = 0.0;
inline constexpr double kStainlessSteel = 0.95; ///< 316L, Zenith-type stents
inline constexpr double kNitinol = 1.05;
inline constexpr double kGold = 8.7;           ///< radio-opaque markers
inline constexpr double kPolyester = 0.026;    ///< PET graft fabric
}  // namespace mu

/// A wire: a polyline swept by a ball of radius `radius_mm` (a chain of capsules whose
/// joints are counted once).
struct WireObject {
  std::vector<Vec3> points_mm;
  bool closed = true;  ///< the last point joins the first (a stent ring)
  double radius_mm = 0.15;
  double mu_per_mm = mu::kStainlessSteel;
};

struct BallObject {
  Vec3 center_mm = Vec3::Zero();
  double radius_mm = 0.5;
  double mu_per_mm = mu::kGold;
};

/// A thin cylindrical shell (graft fabric around one stent): mid-surface radius, wall
/// thickness, axial extent centred on `center_mm` along the unit `axis`.
struct ShellObject {
  Vec3 center_mm = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius_mm = 12.0;
  double half_height_mm = 8.0;
  double thickness_mm = 0.1;
  double mu_per_mm = mu::kPolyester;
};

/// A background solid: an ellipsoid (`cylinder` false) or an elliptic cylinder with flat
/// ends (`cylinder` true): the unit ball/cylinder mapped by x = center + axes · diag(semi) · x'.
/// `excess_mu_per_mm` is added to the surrounding material (negative for gas).
struct SolidObject {
  Vec3 center_mm = Vec3::Zero();
  Mat3 axes = Mat3::Identity();  ///< orthonormal columns
  Vec3 semi_axes_mm = Vec3::Ones();  ///< along axes' columns (cylinder: radii x, y; half height z)
  bool cylinder = false;
  /// Cylinder only: also clipped by the ellipsoid of semi-axes semi_axes_mm ∘ rounding
  /// (each > 1; zero: not clipped), which rounds its rims (a vertebral body's barrel shape:
  /// (1.25, 1.25, 1.25) leaves the flat ends 75 % of the width wide).
  Vec3 rounding = Vec3::Zero();
  double excess_mu_per_mm = mu::kWater;
};

/// Everything the X-rays cross.
struct FluoroScene {
  std::vector<WireObject> wires;
  std::vector<BallObject> markers;
  std::vector<ShellObject> fabric;
  std::vector<SolidObject> background;
};

struct RenderParams {
  int supersample = 3;              ///< sub-rays per pixel side for the device (anti-aliasing)
  double photons_per_pixel = 3000;  ///< mean detected photons per pixel over the image (dose, with AEC)
  bool noise = true;                ///< Poisson noise
  double focal_blur_sigma_px = 0.4;    ///< focal-spot (geometric) unsharpness, on the signal before noise
  double detector_blur_sigma_px = 0.5; ///< scintillator light spread, after the quanta (blurs the noise too)
  double output_mean = 30000;       ///< 16-bit value the mean expected count maps to
};

/// Per-pixel line integral Σ μ·ℓ (dimensionless) of the scene for `camera`'s rays, image of
/// width × height. Device objects averaged over supersample² sub-rays as transmissions, so
/// the result is −log of the mean transmission. No blur, no noise.
Image2D line_integrals(const FluoroScene& scene, const carm::Camera& camera, int width, int height,
                       int supersample);

/// The detector image: expected counts from the line integrals (AEC scales I0 so the
/// image mean is `photons_per_pixel`), focal-spot blurred, Poisson-sampled with `seed`,
/// detector blurred, scaled by output_mean / photons_per_pixel, rounded and clamped to
/// 16 bits. bits_per_pixel = 16.
Image2D render_fluoro(const FluoroScene& scene, const carm::Camera& camera, int width, int height,
                      double pixel_pitch_mm, const RenderParams& params, std::uint64_t seed);

/// Separable Gaussian blur in place (σ in pixels; borders replicate). σ ≤ 0: no-op.
void gaussian_blur(Image2D& image, double sigma_px);

/// An 8-bit contrast-stretched copy for viewing: the 0.5 % and 99.5 % quantiles map to
/// 0 and 255.
Image2D preview_8bit(const Image2D& image);

}  // namespace evar::phantom
