#pragma once
// Internal: the binary wire map of a view (Frangi vesselness inside the centerline band,
// hysteresis threshold, small components removed). Plain buffers, full image size,
// row-major (index u + width·v); OpenCV stays in wire_map.cpp.
#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "imaging/detection.hpp"

namespace evar::imaging {

struct WireMap {
  int width = 0;
  int height = 0;
  int roi_u0 = 0, roi_v0 = 0, roi_width = 0, roi_height = 0;  ///< band bounding box
  std::vector<float> normalized;    ///< view / local background (background ≈ 1, wires < 1)
  std::vector<float> vesselness;    ///< Frangi measure in [0, 1], 0 outside the band
  std::vector<std::uint8_t> band;   ///< 1 inside the mask band around the centerlines
  std::vector<std::uint8_t> wire;   ///< 1 = wire pixel
  /// 1 = vesselness at least the low threshold, connected to a strong pixel or not, straight
  /// or not, inside the band or within the lumen (as far as the band's box reaches: across a
  /// sac the device runs beside the centerline, beyond the stents' band). Not used by the
  /// separation or the first ring fits: a ring refitted where its neighbours put it may use
  /// it (ring_checks.hpp).
  std::vector<std::uint8_t> faint;
  std::vector<int> component;       ///< 8-connected component label of wire pixels, 0 = none
  std::vector<float> orientation;   ///< wire direction at wire pixels, rad in [0, π) (u axis = 0)
  int component_count = 0;          ///< labels are 1..component_count
  double high_threshold = 0.0;      ///< vesselness thresholds used (for the report)
  double low_threshold = 0.0;
};

/// Typical image scale of the context (median px per mm over all centerline points).
double typical_px_per_mm(const DetectionContext& context);

/// Builds the wire map. `px_per_mm` sets the Frangi scales (the wire's apparent width) and
/// the band width; the view has already been validated.
WireMap compute_wire_map(const Image2D& view, const DetectionContext& context,
                         const DetectionParams& params, double px_per_mm);

/// The same into `map`, reusing its buffers' capacity: a detector that keeps one WireMap
/// between views makes no new multi-MB buffers (on this VM their page faults cost more
/// than the filters; docs/PERFORMANCE.md).
void compute_wire_map(const Image2D& view, const DetectionContext& context, const DetectionParams& params,
                      double px_per_mm, WireMap& map);

}  // namespace evar::imaging
