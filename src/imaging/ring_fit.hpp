#pragma once
// Internal: the ring-model fit. Each stent's unloaded wire (ExpectedStent::wire_mm) becomes
// a model of the deployed ring: scaled radially to a deployed radius and axially to a
// deployed height, twisted about its axis, its axis tilted, its centre moved across the
// view — ten parameters (with a taper and an oval of the radius), in 3D, projected with the view's projection matrix. It is fitted
// to the wire map by a truncated chamfer cost (mean over the model's wire of
// min(distance to the nearest wire pixel, τ)²), starting where the separation placed the
// stent (StentRegion::center_px, at the depth of the lumen centerline there, the
// centerline's direction as axis). The lumen bounds the deployed radius.
//
// Why: where neighbouring rings touch or overlap in projection (deployed rings, legs side by
// side) the wire map has no gaps left to split at; the model knows each ring's shape, so a
// wire pixel goes to the fitted ring whose projected wire passes nearest it, and only a
// pixel about as near to two rings (a crossing) is left to neither.
#include <cmath>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "imaging/detection.hpp"
#include "imaging/separation.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {

/// World point X (mm) -> pixel (u, v) with a depth-normalised 3×4 projection
/// (DetectionContext::projection); `depth` (optional) receives its depth along the
/// principal axis, mm.
inline Vec2 project_px(const Mat34& P, const Vec3& X, double* depth = nullptr) {
  const Vec3 x = P.leftCols<3>() * X + P.col(3);
  if (depth) *depth = x.z();
  return {x.x() / x.z(), x.y() / x.z()};
}

/// A stent's place along its own branch, mm: its centre's distance from the branch start
/// where known (ExpectedStent::branch_center_mm), else its place along the device
/// (position_mm). Differences between stents of one branch are the device's spacing.
inline double branch_position_mm(const ExpectedStent& st) {
  return std::isfinite(st.branch_center_mm) ? st.branch_center_mm : st.position_mm;
}

struct RingFit {
  bool fitted = false;          ///< false: no model, no start or no projection (then `reason`)
  std::string reason;           ///< why it was not fitted, or why the fit is not trusted
  Vec3 center_mm = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();    ///< unit, proximal -> distal
  double twist_rad = 0.0;       ///< about the axis, of the local frame's x'
  double radius_mm = 0.0;       ///< deployed radius of the model
  double height_mm = 0.0;       ///< deployed height of the model
  double cost = 0.0;            ///< final chamfer cost, px²
  std::vector<Vec2> curve_px;   ///< the projected model wire, in wire order (a closed loop)
  std::vector<Vec3> wire_mm;    ///< the same in world mm (curve_px is its projection)
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY();  ///< the pose's frame across the axis (clock 0 and 90°)
  double on_wire = 0.0;         ///< fraction of curve_px within `near_px` of a wire pixel
  double on_own_wire = 0.0;     ///< ... of a wire pixel not within `near_px` of another fitted ring's wire
  double in_view = 0.0;         ///< fraction of curve_px inside the wire map's band box
  Vec2 center_px = Vec2::Zero();
  Vec2 axis_px = Vec2::UnitY(); ///< projected axis direction, unit
  double px_per_mm = 0.0;       ///< image scale at the ring's centre
  double sin_tilt = 0.0;        ///< sine of the axis' angle out of the plane normal to the ray
  double lumen_radius_mm = 0.0; ///< widest lumen radius over the stent's height where it was fitted (0 = unknown)
  double off_line_px = 0.0;     ///< distance of center_px from its centerline line's projection
  double reach_from_line_px = 0.0;  ///< how far the fit alone moves a ring started on the line (0.45 × its height)
  int path = -1;                ///< the centerline line (DetectionContext::paths) it was fitted beside
  /// Where the stent's markers (ExpectedStent::marker_positions_mm) appear with this fit's
  /// pose, in full perspective: one set per twist the ring's shape does not tell apart (the
  /// fit's, plus each multiple of 2π/peaks) and per clock sense — the markers tell which.
  /// Empty for a stent without marker positions.
  std::vector<std::vector<Vec2>> marker_candidates_px;
  /// A refit started where its neighbours and the device's spacing put it came back onto
  /// this fit (ring_checks.cpp): the spacing check then allows it twice the slack.
  bool back_from_its_place = false;
};

/// Fits every stent that has a wire model and a start. `near_px` is the distance within
/// which a model sample counts as on the wire (for RingFit::on_wire). `marker_blobs`
/// (detect_markers' candidates; may be empty) settle a branch's place along its centerline
/// line where its wire fits as well a whole number of stents away: the place where blobs lie
/// within `marker_match_mm` of its predicted markers (at least half of them and 2 more than
/// at any other such place) is taken; else the branch's rings say it is ambiguous.
/// `coned_fits` (DetectionParams::coned_fits): a loose main-ring fit where the lumen narrows or widens
/// across the ring is searched again with each row's radius bounded by the lumen over its
/// own half of the ring (a coned ring in its neck), kept where it fits much better.
std::vector<RingFit> fit_rings(const WireMap& map, const DetectionContext& ctx,
                               const std::vector<StentRegion>& start, double near_px,
                               const std::vector<Vec2>& marker_blobs = {}, double marker_match_mm = 2.5,
                               bool coned_fits = true, bool markers_alone = true);

/// Stent i fitted anew from the 3D point `center_mm` (where its trusted neighbours' fits and
/// the device's spacing put it), beside centerline line `path_index`, held within `hold` ×
/// its height of that start, on the wire the other fitted rings j of `fits` with
/// `takes_wire[j]` leave (their projected models' wire within `near_px` taken away: the
/// caller's trusted fits, say — a refused fit beside it may lie on its wire). With
/// `faint_wire` the wire is also WireMap::faint (every pixel of the band or the lumen whose
/// vesselness reaches the wire map's low threshold: the faint struts the hysteresis, the
/// line filter or the band left out). Its RingFit::on_own_wire and cost are measured on that
/// same wire. `coned_fits` as for fit_rings.
RingFit refit_ring_at(const WireMap& map, const DetectionContext& ctx, const std::vector<RingFit>& fits, std::size_t i,
                      int path_index, const Vec3& center_mm, double hold, double near_px,
                      const std::vector<char>& takes_wire, bool faint_wire = false, bool coned_fits = true);

// assign_to_rings (ring_assign.hpp) gives each fitted ring its wire pixels.


}  // namespace evar::imaging
