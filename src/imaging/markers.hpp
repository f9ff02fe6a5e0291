#pragma once
// Internal: radio-opaque markers as sub-pixel centres of compact dark disks.
#include <vector>

#include "core/types.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {

/// Marker centres (pixels) inside the band of `map`, strongest first, at most `max_count`.
/// A marker is a local maximum of the scale-normalised Laplacian of Gaussian of the
/// darkness (1 − normalised intensity; less what is wider than a marker, by a white top-hat
/// with a disk of twice the largest radius) at sigmas r/√2 for radii r around the marker's
/// apparent radius, whose Hessian is round (eigenvalue ratio ≥ 0.5: wires, apices and
/// crossings are elongated), suppressed only within r/2 and merged within r of a stronger
/// one, so that two markers nearly overlapping in projection keep a maximum each; its
/// centre is the darkness-weighted centroid above the local background in a disk of 1.5 r,
/// over the pixels nearer to it than to any other accepted maximum.
/// `max_count` (≥ expected, default expected) lets more blobs through when their assignment
/// to expected positions will reject the spurious ones; the response floor is still set by
/// the `expected` strongest.
/// `stretched` (optional) receives the maxima as strong that are round at no scale (fine-scale
/// eigenvalue ratio in [0.25, 0.5)) and no pair's weaker half, with their centres found the
/// same way: a marker at a strut's end or on a vertebra's edge, the wire or the edge
/// stretching its Hessian, among wire apices and crossings; assign_markers may take one
/// only where a stent's other markers fix its place.
/// `shapes` (optional) receives, per returned centre, the blob's darkness-weighted centroid
/// and covariance (px²) above half its height over a disk of 2.5 marker radii: what
/// assign_markers measures two overlapping markers' separation from.
struct BlobShape {
  Vec2 centroid_px = Vec2::Zero();
  Eigen::Matrix2d covariance_px2 = Eigen::Matrix2d::Zero();
};
std::vector<Vec2> detect_markers(const WireMap& map, double px_per_mm, double marker_diameter_mm, int expected,
                                 int max_count = -1, std::vector<Vec2>* stretched = nullptr,
                                 std::vector<BlobShape>* shapes = nullptr);

/// What is known of an observed stent to predict where its markers appear (pixels).
struct MarkerModel {
  int stent = -1;                     ///< device index
  Vec2 barycenter_px = Vec2::Zero();
  Vec2 axis_px = Vec2::UnitY();       ///< unit, proximal -> distal
  double px_per_mm = 0.0;             ///< image scale at the stent
  double sin_tilt = 0.0;              ///< |sine| of its axis' angle out of the image plane
  double radius_mm = 0.0;             ///< unloaded graft radius (where the markers sit)
  /// Graft radius as deployed: the unloaded one, or the lumen's where the lumen is narrower
  /// (an oversized graft presses on the wall); markers sit at local radius ρ·this/radius_mm.
  double deployed_radius_mm = 0.0;
  double height_mm = 0.0;
  std::vector<Vec3> local_mm;         ///< expected marker positions, stent local frame
  /// Where the markers appear with the stent's fitted 3D ring pose, one set per twist and
  /// clock sense the ring's shape leaves open (RingFit::marker_candidates_px). When given,
  /// assign_markers takes the best of these instead of searching the weak-perspective twist.
  std::vector<std::vector<Vec2>> candidates_px;
};

/// Image positions of `m`'s markers for a twist `twist_rad` about its axis. Weak
/// perspective at the stent: a marker at local (ρ cos θ, ρ sin θ, z) appears at
///   b + ρ'·cos(hθ + φ)·n + (z·k·cos t − τ·ρ'·sin t·sin(hθ + φ))·a,
/// with b, a the barycenter and axis, n = a turned +90°, k px/mm, ρ' = ρ·k·deployed/unloaded
/// radius (not the apparent d_p/d_d: a Z-ring's silhouette between apices is narrower than
/// its cylinder); h = ±1 the clock sense in the image (mirrored or not) and τ = ±1 the tilt
/// sense, which one image does not tell apart.
std::vector<Vec2> predict_markers(const MarkerModel& m, double twist_rad, int hand, int tilt_sense);

/// A found marker: the expected one it is and where it was seen.
struct AssignedMarker {
  int stent = -1;   ///< device index
  int marker = -1;  ///< index into that stent's local_mm
  Vec2 position_px = Vec2::Zero();
  int blob = -1;    ///< index of the blob it came from; −1: a stretched maximum
};

/// Found markers; blobs that none references are near no predicted marker (false
/// positives). Per stent, the twist and senses minimising Σ min(d², (2r)²) over
/// its predicted markers (d: distance to the nearest blob, r = match_mm · px_per_mm) are
/// found on a 1° grid then refined to 0.1° (with MarkerModel::candidates_px, the prediction
/// then used is the candidate set of least cost; the pose offset below stays the weak
/// perspective's); with ≥ 3 blobs within 2r of their predictions,
/// a 2D similarity (shift ≤ r, rotation ≤ 5°, scale within 10 %: the pose's own errors)
/// fitted to them corrects the prediction; then (blob, marker) pairs within r are taken
/// nearest first, each blob and each marker at most once. Then a marker left without a blob
/// shares its neighbour's when the two are predicted closer than `marker_diameter_px` (they
/// overlap into one blob): both go to the blob's centroid ± half their predicted separation
/// — with `shapes` (detect_markers'), the blob's wide centroid ± half the separation its
/// covariance shows along their predicted direction, 2·√(var along − var across).
/// `pose_offset_px` (optional, per model): the mean offset from its predicted markers (best
/// twist and senses, before the similarity) to their nearest blobs within 2r, px; NaN where
/// no blob is within 2r. How far the stent's pose is off where its markers are.
/// `stretched` (optional: detect_markers' stretched maxima): a marker still without a blob,
/// of a stent with ≥ 3 markers found (its prediction corrected by their similarity), takes
/// the nearest stretched maximum within r/2 of its prediction (AssignedMarker::blob = −1).
std::vector<AssignedMarker> assign_markers(const std::vector<Vec2>& blobs, const std::vector<MarkerModel>& models,
                                           double match_mm, double marker_diameter_px,
                                           std::vector<double>* pose_offset_px = nullptr,
                                           const std::vector<Vec2>* stretched = nullptr,
                                           const std::vector<BlobShape>* shapes = nullptr);

}  // namespace evar::imaging
