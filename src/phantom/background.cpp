#include "phantom/background.hpp"

#include <cmath>

#include "core/error.hpp"
#include "phantom/random.hpp"

namespace evar::phantom {
namespace {

SolidObject solid(const Vec3& c, const Vec3& semi, bool cylinder, double excess) {
  SolidObject s;
  s.center_mm = c;
  s.semi_axes_mm = semi;
  s.cylinder = cylinder;
  s.excess_mu_per_mm = excess;
  return s;
}

}  // namespace

std::vector<SolidObject> patient_background(const VesselTree& tree, const BackgroundParams& params, std::uint64_t seed) {
  std::vector<SolidObject> out;
  if (!params.enabled) return out;
  require_positive(params.body_width_mm, "background: body_width_mm");
  require_positive(params.body_depth_mm, "background: body_depth_mm");
  require(params.gas_pockets >= 0, "background: gas_pockets: expected >= 0, found ", params.gas_pockets);
  Rng rng(seed, Stream::Background);
  const auto [lo, hi] = tree.bounds();
  const double zc = 0.5 * (lo.z() + hi.z()), zhalf = 0.5 * (hi.z() - lo.z()) + 150.0;
  // The aorta lies left-anterior of the vertebral bodies; the abdomen's centre between.
  const Vec3 spine_c(-12.0, 38.0, 0.0);
  out.push_back(solid(Vec3(-12.0, 20.0, zc), Vec3(0.5 * params.body_width_mm, 0.5 * params.body_depth_mm, zhalf),
                      true, mu::kWater));
  if (params.spine) {
    constexpr double period = 36.0;  // vertebral body 27 mm + disc 9 mm
    const double cortex = mu::kCorticalBone - mu::kWater, cancellous = mu::kCancellousBone - mu::kWater;
    const double phase = rng.uniform(0.0, period);
    const double sway = rng.uniform(-4.0, 4.0);  // mild scoliosis
    // Vertebral body: a barrel (elliptic cylinder with rounded rims) of cancellous bone in a
    // cortical shell ~1.5 mm thick; seen tangentially the shell gives the denser rim and
    // endplates of a radiograph (dense: dark here). Lumbar body ≈ 46 × 34 mm, 27 mm high (disc 9 mm).
    const Vec3 barrel(1.25, 1.25, 1.3);
    const auto shelled = [&](const Vec3& c, const Vec3& semi, double shell, bool cylinder, double core_mu) {
      SolidObject outer = solid(c, semi, cylinder, cortex), inner = solid(c, semi - Vec3::Constant(shell), cylinder,
                                                                          core_mu - cortex);
      if (cylinder) outer.rounding = inner.rounding = barrel;
      out.push_back(outer);
      out.push_back(inner);
    };
    // Posterior elements: cortical shells around cancellous bone (they read as the oval
    // "eyes" of the pedicles and the teardrop of the spinous process on AP views).
    for (double z = lo.z() - 60.0 + phase; z < hi.z() + 60.0; z += period) {
      const Vec3 c = spine_c + Vec3(sway * std::sin(z / 150.0), 0.0, z);
      shelled(c, Vec3(23.0, 17.0, 13.5), 1.5, true, cancellous);                          // body
      for (double s : {-1.0, 1.0}) {
        shelled(c + Vec3(s * 16.0, 22.0, 3.0), Vec3(4.5, 8.0, 7.0), 1.2, false, cancellous);   // pedicle (runs AP)
        shelled(c + Vec3(s * 36.0, 30.0, 1.0), Vec3(15.0, 4.0, 4.5), 1.0, false, cancellous);  // transverse process
      }
      shelled(c + Vec3(0.0, 36.0, -2.0), Vec3(14.0, 4.0, 10.0), 1.0, false, cancellous);   // lamina
      shelled(c + Vec3(0.0, 50.0, -6.0), Vec3(3.5, 9.0, 9.0), 1.0, false, cancellous);     // spinous process
    }
  }
  for (int k = 0; k < params.gas_pockets; ++k) {
    const Vec3 c(rng.uniform(-110.0, 90.0), rng.uniform(-85.0, -30.0), rng.uniform(lo.z(), hi.z()));
    const Vec3 semi(rng.uniform(5.0, 17.0), rng.uniform(5.0, 12.0), rng.uniform(5.0, 17.0));
    out.push_back(solid(c, semi, false, mu::kAir - mu::kWater));
  }
  return out;
}

}  // namespace evar::phantom
