#pragma once
// Internal: a fitted ring model deformed apex by apex onto its own wire.
//
// Why: the ring model of ring_fit.hpp moves, scales, tilts and ovals the device's ring as a
// whole. A ring pressed into a small or irregular lumen (a leg in its iliac) is irregular
// apex by apex: on the bifurcated phantoms' leg rings the apices' radii range over 4.0–7.4 mm
// on one ring, their clock angles are 33–44° apart instead of 36°, their heights vary by
// ±0.6 mm; the rigid model fitted to such a ring's own wire alone is up to 3–5 px off its
// barycenter (tests/imaging/cases/test_ring_model_truth.cpp).
//
// The deformation: each apex j (an extremum of z along the wire) and points along each
// strut move by a 3D vector d_j; a wire sample between two such points (by clock angle)
// moves by their linear blend. Fitted by
// iterated closest points, both ways — each model sample to its nearest wire pixel, each
// of the ring's own wire pixels to its nearest point of the model — solved as linear least
// squares in the d_j with the projection's analytic Jacobian, with a prior holding each
// d_j near zero and near its same-row neighbours' (the graft keeps apices of one row
// together).
//
// detect_stents measures with it the loose fits whose rigid model does not span their wire
// (DetectionParams::deform_loose_fits: on seeds 1–16, 21 rings, hull barycenters 1.54 px
// off on average, deformed 0.47). Not the close fits: there its own-wire pixels (blurred
// band, noise, the crossings of other rings) pulled the main rings' barycenters off (mean of
// the cases' means 0.45 -> 0.51 px). It is the model the legs need (docs/imaging.md, "Open
// problems"): on each leg ring's own truth wire it brings the rigid model's 1.05–1.54 px
// down to 0.47–0.76 px (tests/imaging/cases/test_ring_model_truth.cpp).
#include <vector>

#include "core/types.hpp"
#include "imaging/ring_fit.hpp"

namespace evar::imaging {

struct DeformParams {
  double prior_mm = 1.5;        ///< sd of an apex's displacement about the rigid pose
  double row_mm = 1.0;          ///< sd of the difference of two neighbouring apices of one row
  double match_px = 3.0;        ///< closest points farther than this are not matched (from half the iterations on)
  double first_match_px = 8.0;  ///< ... at the first iteration (decreasing linearly to match_px)
  int iterations = 12;
  /// Points moved along each strut between its apices (2: its thirds; on the leg rings'
  /// own truth wire, mean centre error 0.64 px with 1, 0.58 with 2, 0.58 with 3).
  int strut_points = 2;
};

struct DeformedRing {
  bool deformed = false;        ///< false: fewer than 4 apices or no wire (then the rest is the rigid model's)
  std::vector<Vec3> wire_mm;    ///< deformed samples, world
  std::vector<Vec2> curve_px;   ///< their projections
  Vec2 centroid_px = Vec2::Zero();  ///< 2D-length centroid of curve_px (the projected wire's)
  double forward_rms_px = 0.0;  ///< rms distance, matched model samples -> wire
  double reverse_rms_px = 0.0;  ///< ... matched own wire pixels -> model
  int apices = 0;
};

/// Deforms the fitted ring `fit` (its RingFit::wire_mm, centre, axis and frame; projected
/// with the 3×4 `P`, depth-normalised) onto `wire_px` (pixel centres of the wire the ring may
/// use: its own).
DeformedRing deform_ring(const RingFit& fit, const Mat34& P, const std::vector<Vec2>& wire_px,
                         const DeformParams& params = {});

}  // namespace evar::imaging
