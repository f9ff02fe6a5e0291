#pragma once
// Framing the phantom's C-arm view on the deployed device, so that every stent is in the
// image (the method reconstructs all stents from one view).
#include <vector>

#include "core/types.hpp"
#include "io/case_spec.hpp"

namespace evar::phantom {

/// How much of the detector the device's projection needs.
struct FramingReport {
  Vec2 min_px = Vec2::Zero();  ///< bounding box of the projected points, pixels
  Vec2 max_px = Vec2::Zero();
  bool fits = false;           ///< inside the detector with the requested margin
};

/// Bounding box of `points_mm` projected by the C-arm `carm` (FORMATS.md conventions), and
/// whether it keeps `margin` × width/height free on every side of the detector.
FramingReport projected_extent(const io::CarmParams& carm, const std::vector<Vec3>& points_mm, double margin);

/// The C-arm `carm` with its isocenter at the centre of the bounding box of `points_mm`
/// and, when the projection does not fit with `margin`, the object moved toward the
/// detector: source_to_isocenter_mm grows (lower magnification) until it fits, capped at
/// `max_source_to_isocenter_mm` (then the view is left as close as allowed; the caller
/// checks `projected_extent`). Angles, detector and SID are unchanged.
io::CarmParams frame_points(io::CarmParams carm, const std::vector<Vec3>& points_mm, double margin,
                            double max_source_to_isocenter_mm);

}  // namespace evar::phantom
