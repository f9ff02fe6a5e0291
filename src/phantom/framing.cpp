#include "phantom/framing.hpp"

#include <algorithm>
#include <limits>

#include "carm/carm_geometry.hpp"
#include "core/error.hpp"

namespace evar::phantom {

FramingReport projected_extent(const io::CarmParams& carm, const std::vector<Vec3>& points_mm, double margin) {
  require(!points_mm.empty(), "phantom framing: expected at least one device point, found none");
  const carm::Camera camera = carm::from_carm(carm, "phantom: view");
  FramingReport r;
  r.min_px = Vec2::Constant(std::numeric_limits<double>::infinity());
  r.max_px = -r.min_px;
  for (const Vec3& x : points_mm) {
    const Vec2 p = camera.project(x).pixel;
    r.min_px = r.min_px.cwiseMin(p);
    r.max_px = r.max_px.cwiseMax(p);
  }
  // Pixel centres run from 0 to size − 1.
  const Vec2 size(carm.width_px - 1.0, carm.height_px - 1.0);
  const Vec2 lo = margin * size, hi = (1.0 - margin) * size;
  r.fits = (r.min_px.array() >= lo.array()).all() && (r.max_px.array() <= hi.array()).all();
  return r;
}

io::CarmParams frame_points(io::CarmParams carm, const std::vector<Vec3>& points_mm, double margin,
                            double max_source_to_isocenter_mm) {
  require(!points_mm.empty(), "phantom framing: expected at least one device point, found none");
  Vec3 lo = points_mm.front(), hi = points_mm.front();
  for (const Vec3& x : points_mm) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  carm.isocenter_mm = 0.5 * (lo + hi);
  // The projected size scales as SID / depth: the half-extent about the principal point
  // shrinks by the ratio of the old to the new source distance. A few rounds absorb the
  // perspective (depth varies across the device) and the off-centre bounding box.
  for (int round = 0; round < 8; ++round) {
    const FramingReport r = projected_extent(carm, points_mm, margin);
    if (r.fits || carm.source_to_isocenter_mm >= max_source_to_isocenter_mm) break;
    const Vec2 centre(0.5 * (carm.width_px - 1.0), 0.5 * (carm.height_px - 1.0));
    const Vec2 allowed = (0.5 - margin) * Vec2(carm.width_px - 1.0, carm.height_px - 1.0);
    const Vec2 needed = (r.max_px - centre).cwiseAbs().cwiseMax((r.min_px - centre).cwiseAbs());
    const double scale = std::max(needed.x() / allowed.x(), needed.y() / allowed.y());
    // 1 % over the linear estimate so that the loop ends from above, not asymptotically.
    carm.source_to_isocenter_mm =
        std::min(max_source_to_isocenter_mm, carm.source_to_isocenter_mm * std::max(scale * 1.01, 1.0 + 1e-3));
  }
  return carm;
}

}  // namespace evar::phantom
