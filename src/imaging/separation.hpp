#pragma once
// Internal: splits the wire map into one pixel set per stent, using the device (stents per
// branch, order, positions, heights) and the projected lumen centerline.
//
// Each projected centerline line is first moved onto the device's own route (the middle of
// the wire seen around it: the device crosses a sac straighter than the lumen's
// centerline). Every wire pixel is then parameterised by the 3D arc length s (mm) of its
// nearest point on a line — 3D arc length, so that foreshortening does not change the
// device's spacing. Along each line the wire density profile is matched to the device's
// template (one box per stent, empty gaps between; where the lumen is wider than the
// stents, a ring's front and back are allowed a tilt of its own). The boundaries between
// neighbours are put at the density minima near the fitted gaps, and connected wire
// components vote so that a ring protruding past a boundary stays whole. Never a guess:
// neighbours whose wires are one component *and* dense at the split, a stent sharing wire
// with a neighbour that cannot be separated or no gap to it, legs side by side where their
// lines coincide —
// these get a reason instead of wires that may belong to another stent.
#include <string>
#include <vector>

#include "core/types.hpp"
#include "imaging/detection.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {

struct StentRegion {
  std::vector<int> pixels;   ///< wire-map pixel indices (u + width·v)
  /// Wire pieces beside the ring (trim_pieces_beside), left out of `pixels`: the device check
  /// still sees them, so that a neighbour's wire in them keeps the stent refused as before.
  std::vector<int> beside_pixels;
  std::string reason;        ///< "" = separable and found; else why not observed
  int path = -1;             ///< centerline line it was fitted on
  double s_center_mm = 0.0;  ///< fitted barycenter arc length along that line
  Vec2 center_px = Vec2::Zero();  ///< that point in the image (on the line moved onto the device's route);
                                  ///< after a ring fit, the fitted model's projected centre
  bool model_fits = false;        ///< a ring model fits its wire closely (then center_px is the barycenter)
  std::vector<Vec2> model_curve_px;  ///< the fitted ring model's projected wire (empty without a fit)
  /// The stent's markers as its fitted ring's pose puts them (RingFit::marker_candidates_px).
  std::vector<std::vector<Vec2>> marker_candidates_px;
  /// A loose fit's model deformed apex by apex onto the ring's own wire (ring_deform.hpp;
  /// DetectionParams::deform_loose_fits): its projected wire and that wire's centroid. Empty
  /// where not deformed.
  std::vector<Vec2> deformed_curve_px;
  Vec2 deformed_center_px = Vec2::Zero();
  /// A leg's ring observed by its ring fit (detection.cpp): measured by its deformed model,
  /// and only where that agrees with the rigid one (DetectionParams::leg_measure_agreement).
  bool leg_ring = false;
  double s_low_mm = 0.0;     ///< its interval along the line (boundaries to neighbours)
  double s_high_mm = 0.0;
  Vec2 axis_prior_px = Vec2::UnitY();  ///< projected centerline direction over the stent
  double px_per_mm = 0.0;    ///< image scale at the stent
  double sin_tilt = 0.0;     ///< sine of the centerline's angle out of the image plane there
  double lumen_radius_mm = 0.0;  ///< widest lumen radius over the stent's fitted height, mm (0 = unknown)
};

/// One region per expected stent (device order).
std::vector<StentRegion> separate_stents(const WireMap& map, const DetectionContext& context,
                                         const DetectionParams& params);

/// Lumen radius of `path` at arc length `s_mm` (linear between points, clamped to the
/// line), mm; `fallback` when the line has none.
double lumen_radius_at(const ProjectedPath& path, double s_mm, double fallback);

/// Point of `path` at arc length `s_mm` (clamped to the line), pixels, and its px per mm.
Vec2 path_point_at(const ProjectedPath& path, double s_mm, double* px_per_mm = nullptr);

}  // namespace evar::imaging
