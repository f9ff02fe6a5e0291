#include <gtest/gtest.h>

#include <cmath>

#include "carm/carm_geometry.hpp"
#include "phantom/chords.hpp"
#include "phantom/fluoro.hpp"

using namespace evar;
using namespace evar::phantom;

namespace {

// Mobile C-arm (REFERENCES.md): SID 1020 mm, SOD 530 mm; pixels binned 2×2 to 0.388 mm.
// An odd image size puts the principal point on a pixel centre (128, 128), so the central
// row's rays lie in the plane z = 0 through the isocenter.
constexpr double kSid = 1020.0, kSod = 530.0, kPitch = 0.388;
constexpr int kSize = 257;

carm::Camera ap_camera() {
  io::CarmParams c;
  c.source_to_detector_mm = kSid;
  c.source_to_isocenter_mm = kSod;
  c.pixel_pitch_mm = kPitch;
  c.width_px = kSize;
  c.height_px = kSize;
  return carm::from_carm(c, "test");
}

// A straight wire along the patient's z axis through the isocenter, sampled every 0.5 mm
// (so joints are exercised: the central row passes exactly through one).
WireObject straight_wire(double radius, double mu_per_mm) {
  WireObject w;
  w.closed = false;
  w.radius_mm = radius;
  w.mu_per_mm = mu_per_mm;
  for (int k = -100; k <= 100; ++k) w.points_mm.push_back(Vec3(0, 0, 0.5 * k));
  return w;
}

// Distance from the wire axis to the ray through column u of the central row: the ray lies
// in the plane z = 0, the axis pierces it at the isocenter, SOD from the source.
double ray_axis_distance(int u) {
  const double x_det = (u - (kSize - 1) / 2.0) * kPitch;
  return kSod * std::abs(x_det) / std::hypot(x_det, kSid);
}

TEST(Fluoro, StraightWireHasTheAnalyticTransmissionProfile) {
  const double r = 0.2, mu_w = mu::kStainlessSteel;
  FluoroScene scene;
  scene.wires.push_back(straight_wire(r, mu_w));
  RenderParams rp;
  rp.supersample = 1;
  rp.noise = false;
  rp.focal_blur_sigma_px = 0.0;
  rp.detector_blur_sigma_px = 0.0;
  const carm::Camera cam = ap_camera();
  const Image2D img = render_fluoro(scene, cam, kSize, kSize, kPitch, rp, 1);
  const int v = (kSize - 1) / 2;
  const double open = img.at(10, v);  // far from the wire: transmission 1
  int on_wire = 0;
  for (int u = 118; u <= 138; ++u) {
    const double d = ray_axis_distance(u);
    const double expected = d < r ? std::exp(-mu_w * 2.0 * std::sqrt(r * r - d * d)) : 1.0;
    on_wire += d < r;
    // The acceptance: the profile within 2 % of the analytic transmission.
    EXPECT_NEAR(img.at(u, v) / open, expected, 0.02 * expected) << "u = " << u << ", d = " << d;
  }
  EXPECT_GE(on_wire, 1);  // the wire (0.4 mm, magnified ×1.92, pitch 0.388) covers pixels
  // Dark wire: the central pixel attenuated by exp(−μ·2r).
  EXPECT_NEAR(img.at(v, v) / open, std::exp(-mu_w * 2.0 * r), 1e-3);
}

TEST(Fluoro, GoldMarkerAndBallChord) {
  // A ray through a ball's centre crosses its diameter; one at distance d crosses 2√(r²−d²).
  const Vec3 o(0, 530, 0), d(0, -1, 0);
  EXPECT_NEAR(ray_sphere(o, d, Vec3::Zero(), 0.5).length(), 1.0, 1e-12);
  EXPECT_NEAR(ray_sphere(o, d, Vec3(0.3, 0, 0), 0.5).length(), 2.0 * 0.4, 1e-12);
  EXPECT_NEAR(capsule_chord(o, d, Vec3(0, 0, -5), Vec3(0, 0, 5), 0.5), 1.0, 1e-12);
  // Along the capsule's axis: the segment plus both caps.
  EXPECT_NEAR(capsule_chord(o, d, Vec3(0, -5, 0), Vec3(0, 5, 0), 0.5), 11.0, 1e-9);
  FluoroScene scene;
  scene.markers.push_back({Vec3::Zero(), 0.5, mu::kGold});
  const Image2D L = line_integrals(scene, ap_camera(), kSize, kSize, 1);
  EXPECT_NEAR(L.at(128, 128), mu::kGold * 1.0, 1e-4);  // float storage
}

TEST(Fluoro, RoundedCylinderIsClippedByItsEllipsoid) {
  // A vertebral-body barrel: elliptic cylinder (semi-axes 10, 8; half height 6 mm) clipped
  // by the ellipsoid of semi-axes (1.25·10, 1.25·8, 1.3·6). Seen along y: through the
  // middle the cylinder's 2·8 mm (the ellipsoid is wider there); near the end plate, at
  // height z, the ellipsoid's 2·1.25·8·√(1 − (z / 7.8)²), shorter than the cylinder's.
  FluoroScene scene;
  SolidObject barrel;
  barrel.semi_axes_mm = Vec3(10, 8, 6);
  barrel.cylinder = true;
  barrel.rounding = Vec3(1.25, 1.25, 1.3);
  barrel.excess_mu_per_mm = 1.0;  // the line integral reads as the chord in mm
  scene.background.push_back(barrel);
  const Image2D L = line_integrals(scene, ap_camera(), kSize, kSize, 1);
  EXPECT_NEAR(L.at(128, 128), 16.0, 1e-4);  // float storage
  // Row 128 + 27: the ray meets the isocenter plane at |z| = 27·pitch·SOD/SID = 5.44 mm.
  const double z = 27 * kPitch * kSod / kSid;
  const double expected = 2.0 * 1.25 * 8.0 * std::sqrt(1.0 - std::pow(z / 7.8, 2));
  ASSERT_LT(expected, 16.0);  // the rounding is what limits this chord
  // The ray is tilted by z/SOD: across the barrel's ±8 mm depth its height changes by
  // 8·z/SOD = 0.08 mm, and the chord's slope there is |d chord/dz| ≈ 2.5 (at z = 5.4).
  EXPECT_NEAR(L.at(128, 128 + 27), expected, 2.5 * 8.0 * z / kSod + 1e-3);
}

TEST(Fluoro, FabricShellChordIsTheAnnulus) {
  // A thin shell seen side-on: at the centre two walls (2·t), tangent to the inner wall
  // 2√(Ro² − Ri²).
  const Vec3 o(0, 530, 0), d(0, -1, 0);
  const double Ro = 12.05, Ri = 11.95;
  const auto chord = [&](double x) {
    const Vec3 oo = o + Vec3(x, 0, 0);
    return ray_cylinder(oo, d, Vec3(0, 0, -8), Vec3::UnitZ(), 16, Ro).length() -
           ray_cylinder(oo, d, Vec3(0, 0, -8), Vec3::UnitZ(), 16, Ri).length();
  };
  EXPECT_NEAR(chord(0.0), 0.2, 1e-9);
  EXPECT_NEAR(chord(Ri), 2.0 * std::sqrt(Ro * Ro - Ri * Ri), 1e-9);
}

TEST(Fluoro, NoiseIsDeterministicFromTheSeed) {
  FluoroScene scene;
  scene.wires.push_back(straight_wire(0.15, mu::kStainlessSteel));
  SolidObject body;
  body.cylinder = true;
  body.semi_axes_mm = Vec3(150, 100, 500);
  scene.background.push_back(body);
  RenderParams rp;
  rp.photons_per_pixel = 500;
  rp.focal_blur_sigma_px = 0.0;
  rp.detector_blur_sigma_px = 0.6;
  const carm::Camera cam = ap_camera();
  const Image2D a = render_fluoro(scene, cam, kSize, kSize, kPitch, rp, 5);
  const Image2D b = render_fluoro(scene, cam, kSize, kSize, kPitch, rp, 5);
  const Image2D c = render_fluoro(scene, cam, kSize, kSize, kPitch, rp, 6);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
  // Poisson statistics: relative std of a flat region ≈ 1/√N with N the local expected
  // count ≈ the image mean (the body is nearly flat there; the wire is far away).
  double m = 0, m2 = 0;
  int n = 0;
  for (int v = 20; v < 60; ++v)
    for (int u = 20; u < 60; ++u) {
      m += a.at(u, v);
      m2 += double(a.at(u, v)) * a.at(u, v);
      ++n;
    }
  m /= n;
  const double sd = std::sqrt(m2 / n - m * m);
  // Detector blur σ = 0.6 px divides the white-noise std by 2σ√π = 2.13 (the inverse L2 norm
  // of the continuous kernel; the sampled one differs by < 5 %); allow ±25 % for the local
  // count's offset from the mean and the estimate from 1600 correlated pixels.
  const double expected = m / std::sqrt(500.0) / (2.0 * 0.6 * std::sqrt(M_PI));
  EXPECT_NEAR(sd, expected, 0.25 * expected);
}

}  // namespace
