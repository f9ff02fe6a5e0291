#include "phantom/fluoro.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "phantom/chords.hpp"
#include "phantom/random.hpp"

namespace evar::phantom {
namespace {

// Sub-ray raster: sub-ray (i, j) of the W·ss × H·ss grid looks through pixel position
// ((i + 0.5) / ss − 0.5, (j + 0.5) / ss − 0.5).
struct SubRaster {
  const carm::Camera& camera;
  int ss, nw, nh;
  std::vector<float> L;  // Σ μ·ℓ per sub-ray

  Vec2 pixel(int i, int j) const { return {(i + 0.5) / ss - 0.5, (j + 0.5) / ss - 0.5}; }

  // Sub-ray index box covering the projections of `pts` widened by `radius_mm`; false if
  // off-image. Points behind the source make the box the whole image.
  bool box(const Vec3* pts, int n, double radius_mm, int& i0, int& i1, int& j0, int& j1) const {
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (int k = 0; k < n; ++k) {
      const carm::ImagePoint ip = camera.project(pts[k]);
      if (!(ip.depth_mm > 1.0)) {
        i0 = 0, i1 = nw - 1, j0 = 0, j1 = nh - 1;
        return true;
      }
      const double m = radius_mm * camera.px_per_mm_at_depth(ip.depth_mm).maxCoeff() + 1.0;
      u0 = std::min(u0, ip.pixel.x() - m), u1 = std::max(u1, ip.pixel.x() + m);
      v0 = std::min(v0, ip.pixel.y() - m), v1 = std::max(v1, ip.pixel.y() + m);
    }
    i0 = std::max(0, static_cast<int>(std::floor((u0 + 0.5) * ss)));
    i1 = std::min(nw - 1, static_cast<int>(std::ceil((u1 + 0.5) * ss)));
    j0 = std::max(0, static_cast<int>(std::floor((v0 + 0.5) * ss)));
    j1 = std::min(nh - 1, static_cast<int>(std::ceil((v1 + 0.5) * ss)));
    return i0 <= i1 && j0 <= j1;
  }

  // Adds weight · chord(o, d) over the box.
  template <class Chord>
  void add(int i0, int i1, int j0, int j1, double weight, const Chord& chord) {
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const carm::Ray ray = camera.back_project(pixel(i, j));
        const double c = chord(ray.origin_mm, ray.direction);
        if (c != 0.0) L[static_cast<std::size_t>(i) + static_cast<std::size_t>(nw) * j] += static_cast<float>(weight * c);
      }
  }
};

Interval solid_interval(const SolidObject& s, const Vec3& o, const Vec3& d) {
  const Vec3 inv = s.semi_axes_mm.cwiseInverse();
  const Vec3 ol = inv.asDiagonal() * (s.axes.transpose() * (o - s.center_mm));
  const Vec3 dl = inv.asDiagonal() * (s.axes.transpose() * d);
  if (!s.cylinder) return ray_unit_ball_local(ol, dl);
  Interval r = ray_unit_cylinder_local(ol, dl);
  if (s.rounding.x() > 0.0 && !r.empty()) {
    // The same affine frame scaled by the rounding: the ray parameter t is unchanged.
    const Vec3 k = s.rounding.cwiseInverse();
    const Interval e = ray_unit_ball_local(k.asDiagonal() * ol, k.asDiagonal() * dl);
    r = {std::max(r.t0, e.t0), std::min(r.t1, e.t1)};
  }
  return r;
}

}  // namespace

Image2D line_integrals(const FluoroScene& scene, const carm::Camera& camera, int width, int height, int supersample) {
  require(width > 0 && height > 0, "render: image size: expected positive, found ", width, " x ", height);
  require(supersample >= 1 && supersample <= 8, "render: supersample: expected 1..8, found ", supersample);
  SubRaster R{camera, supersample, width * supersample, height * supersample, {}};
  R.L.assign(static_cast<std::size_t>(R.nw) * R.nh, 0.0f);
  int i0, i1, j0, j1;
  for (const WireObject& w : scene.wires) {
    const auto& P = w.points_mm;
    const std::size_t n = P.size();
    require(n >= 2 && w.radius_mm > 0.0, "render: wire: expected >= 2 points and a positive radius");
    const std::size_t nseg = w.closed ? n : n - 1;
    for (std::size_t s = 0; s < nseg; ++s) {
      const Vec3 seg[2] = {P[s], P[(s + 1) % n]};
      if (!R.box(seg, 2, w.radius_mm, i0, i1, j0, j1)) continue;
      R.add(i0, i1, j0, j1, w.mu_per_mm, [&](const Vec3& o, const Vec3& d) {
        return capsule_chord(o, d, seg[0], seg[1], w.radius_mm);
      });
    }
    // Consecutive capsules share their joint ball: count it once.
    for (std::size_t k = w.closed ? 0 : 1; k < (w.closed ? n : n - 1); ++k) {
      if (!R.box(&P[k], 1, w.radius_mm, i0, i1, j0, j1)) continue;
      R.add(i0, i1, j0, j1, -w.mu_per_mm,
            [&](const Vec3& o, const Vec3& d) { return ray_sphere(o, d, P[k], w.radius_mm).length(); });
    }
  }
  for (const BallObject& b : scene.markers) {
    if (!R.box(&b.center_mm, 1, b.radius_mm, i0, i1, j0, j1)) continue;
    R.add(i0, i1, j0, j1, b.mu_per_mm,
          [&](const Vec3& o, const Vec3& d) { return ray_sphere(o, d, b.center_mm, b.radius_mm).length(); });
  }
  for (const ShellObject& f : scene.fabric) {
    const Vec3 e = f.axis.normalized();
    const Vec3 a = f.center_mm - f.half_height_mm * e;
    const double ro = f.radius_mm + 0.5 * f.thickness_mm, ri = f.radius_mm - 0.5 * f.thickness_mm;
    const Vec3 ends[2] = {a, f.center_mm + f.half_height_mm * e};
    if (!R.box(ends, 2, ro, i0, i1, j0, j1)) continue;
    const double len = 2.0 * f.half_height_mm;
    R.add(i0, i1, j0, j1, f.mu_per_mm, [&](const Vec3& o, const Vec3& d) {
      return ray_cylinder(o, d, a, e, len, ro).length() - ray_cylinder(o, d, a, e, len, ri).length();
    });
  }

  // Pixel = −log(mean sub-ray device transmission) + background at the pixel centre.
  Image2D out;
  out.width = width;
  out.height = height;
  out.bits_per_pixel = 32;
  out.pixels.assign(static_cast<std::size_t>(width) * height, 0.0f);
  const double inv = 1.0 / (supersample * supersample);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      double t = 0.0;
      for (int j = 0; j < supersample; ++j)
        for (int i = 0; i < supersample; ++i)
          t += std::exp(-std::max(0.0f, R.L[static_cast<std::size_t>(u * supersample + i) +
                                             static_cast<std::size_t>(R.nw) * (v * supersample + j)]));
      out.at(u, v) = static_cast<float>(-std::log(t * inv));
    }
  if (!scene.background.empty()) {
    // One ray per pixel centre (the background is smooth), each solid only over the
    // image box of its bounding box's corners.
    std::vector<Vec3> dirs(static_cast<std::size_t>(width) * height);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) dirs[static_cast<std::size_t>(u) + static_cast<std::size_t>(width) * v] = camera.back_project(Vec2(u, v)).direction;
    const Vec3 src = camera.source_mm();
    SubRaster pix{camera, 1, width, height, {}};
    for (const SolidObject& s : scene.background) {
      Vec3 corners[8];
      for (int k = 0; k < 8; ++k)
        corners[k] = s.center_mm + s.axes * Vec3((k & 1 ? 1 : -1) * s.semi_axes_mm.x(), (k & 2 ? 1 : -1) * s.semi_axes_mm.y(),
                                                 (k & 4 ? 1 : -1) * s.semi_axes_mm.z());
      if (!pix.box(corners, 8, 0.0, i0, i1, j0, j1)) continue;
      for (int v = j0; v <= j1; ++v)
        for (int u = i0; u <= i1; ++u) {
          const std::size_t k = static_cast<std::size_t>(u) + static_cast<std::size_t>(width) * v;
          const double len = solid_interval(s, src, dirs[k]).length();
          if (len > 0.0) out.pixels[k] += static_cast<float>(s.excess_mu_per_mm * len);
        }
    }
  }
  return out;
}

void gaussian_blur(Image2D& image, double sigma_px) {
  if (!(sigma_px > 0.0)) return;
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_px)));
  std::vector<double> k(2 * r + 1);
  double sum = 0.0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = std::exp(-0.5 * i * i / (sigma_px * sigma_px));
  for (double& w : k) w /= sum;
  const int W = image.width, H = image.height;
  std::vector<float> tmp(image.pixels.size());
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      double acc = 0.0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * image.at(std::clamp(u + i, 0, W - 1), v);
      tmp[static_cast<std::size_t>(u) + static_cast<std::size_t>(W) * v] = static_cast<float>(acc);
    }
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      double acc = 0.0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * tmp[static_cast<std::size_t>(u) + static_cast<std::size_t>(W) * std::clamp(v + i, 0, H - 1)];
      image.at(u, v) = static_cast<float>(acc);
    }
}

Image2D render_fluoro(const FluoroScene& scene, const carm::Camera& camera, int width, int height,
                      double pixel_pitch_mm, const RenderParams& params, std::uint64_t seed) {
  require_positive(params.photons_per_pixel, "render: photons_per_pixel");
  require_positive(params.output_mean, "render: output_mean");
  require(params.focal_blur_sigma_px >= 0.0 && params.detector_blur_sigma_px >= 0.0,
          "render: blur sigmas: expected >= 0, found ", params.focal_blur_sigma_px, " and ", params.detector_blur_sigma_px);
  Image2D img = line_integrals(scene, camera, width, height, params.supersample);
  double mean_t = 0.0;
  for (float& p : img.pixels) {
    p = std::exp(-p);
    mean_t += p;
  }
  mean_t /= static_cast<double>(img.pixels.size());
  require(mean_t > 0.0, "render: no X-rays reach the detector (mean transmission 0)");
  const double i0 = params.photons_per_pixel / mean_t;  // automatic exposure control
  for (float& p : img.pixels) p = static_cast<float>(p * i0);
  gaussian_blur(img, params.focal_blur_sigma_px);
  Rng rng(seed, Stream::Noise);
  if (params.noise)
    for (float& p : img.pixels) p = static_cast<float>(rng.poisson(p));
  gaussian_blur(img, params.detector_blur_sigma_px);
  const double gain = params.output_mean / params.photons_per_pixel;
  for (float& p : img.pixels) p = static_cast<float>(std::clamp(std::round(p * gain), 0.0, 65535.0));
  img.bits_per_pixel = 16;
  img.spacing_mm = Vec2::Constant(pixel_pitch_mm);
  return img;
}

Image2D preview_8bit(const Image2D& image) {
  require(!image.empty(), "preview: empty image");
  std::vector<float> sorted = image.pixels;
  const auto q = [&](double f) {
    auto it = sorted.begin() + static_cast<long>(f * static_cast<double>(sorted.size() - 1));
    std::nth_element(sorted.begin(), it, sorted.end());
    return static_cast<double>(*it);
  };
  double lo = q(0.005), hi = q(0.995);
  if (!(hi - lo > 1e-6 * std::max(1.0, std::abs(hi)))) {  // nearly flat image: full range
    const auto [mn, mx] = std::minmax_element(image.pixels.begin(), image.pixels.end());
    lo = *mn;
    hi = std::max(static_cast<double>(*mx), lo + 1.0);
  }
  Image2D out = image;
  out.bits_per_pixel = 8;
  for (float& p : out.pixels) p = static_cast<float>(std::round(std::clamp((p - lo) / (hi - lo), 0.0, 1.0) * 255.0));
  return out;
}

}  // namespace evar::phantom
