#pragma once
// Stent detection in one intra-operative fluoroscopy view (the method's "Data acquisition"):
// Frangi vesselness + masks -> binary wire map -> one region per stent, separated with what
// is known of the device and the projected lumen centerline -> per stent: convex hull,
// 2D barycenter, apparent proximal/distal diameters, wire pixels, radio-opaque markers.
//
// Image frame: pixel (u, v), u = column, v = row, (0, 0) = centre of the top-left pixel.
// Plain types and Eigen only: ITK and OpenCV stay inside the .cpp files.
#include <limits>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/types.hpp"

namespace evar::imaging {

/// One lumen centerline line (proximal inlet -> one distal outlet) projected on the view.
/// The three arrays have one entry per centerline point, in order along the line.
struct ProjectedPath {
  std::vector<Vec2> points_px;     ///< projected point (u, v), pixels
  std::vector<double> arc_mm;      ///< 3D arc length from the line's first point, mm, increasing
  std::vector<double> px_per_mm;   ///< image scale at the point's depth: pixels per mm of
                                   ///< object size parallel to the detector (magnification / pitch)
  std::vector<double> radius_mm;   ///< lumen radius at the point (max inscribed sphere), mm;
                                   ///< empty if unknown (then the stents' own radii are used)
  /// The centerline points themselves (world mm, same order), for the ring fit's 3D start
  /// (ring_fit.hpp); empty if unknown (then stents are separated on the profile alone).
  std::vector<Vec3> points_mm;
};

/// What the device says about one stent, as needed to find it in the image.
struct ExpectedStent {
  int branch = 0;              ///< index into DetectionContext::branches
  double position_mm = 0.0;    ///< barycenter's distance along the device from the proximal
                               ///< end of the main branch (branch start projected on the main
                               ///< axis + center_mm), unloaded device
  double height_mm = 0.0;
  double diameter_mm = 0.0;    ///< unloaded (fully expanded) diameter
  double wire_length_mm = 0.0; ///< length of its wire path (for the "too little wire" check)
  int markers = 0;             ///< radio-opaque markers on it (own + on fenestration rims)
  /// Where they are on the unloaded stent, mm, in its local frame (device.hpp: origin at the
  /// barycenter, z' along the branch proximal -> distal, clock angles from x' towards y'):
  /// its own markers, then each fenestration's, in device order. Empty when only the count
  /// is known; then markers go to the stent whose hull holds them.
  std::vector<Vec3> marker_positions_mm;
  /// The unloaded wire centerline, local frame (as marker_positions_mm), sampled ≤ 0.5 mm
  /// apart, and the twist symmetry 2π/peaks of its shape: the ring model fitted to the image
  /// (ring_fit.hpp). Empty when unknown (no ring fit for this stent).
  std::vector<Vec3> wire_mm;
  int peaks = 0;
  /// Its centre's distance along its own branch from the branch start, mm (the spacing of a
  /// leg's stents along the leg); NaN when unknown (then position_mm differences are used).
  double branch_center_mm = std::numeric_limits<double>::quiet_NaN();
};

/// A device branch and the stents on it, proximal -> distal (device indices).
struct BranchContext {
  std::string id;
  std::vector<int> stents;
};

/// What is known before looking at the image. Built from case + camera + device by
/// `build_detection_context` (context.hpp); tests build it by hand.
struct DetectionContext {
  int image_width_px = 0;      ///< the camera's detector size: the view must match
  int image_height_px = 0;
  double wire_diameter_mm = 0.3;
  double marker_diameter_mm = 1.0;  ///< apparent size of a marker blob in the object, mm
  std::vector<ProjectedPath> paths;     ///< lumen centerline lines, >= 1
  std::vector<ExpectedStent> stents;    ///< device order = stent index
  std::vector<BranchContext> branches;  ///< branches[0] is the main branch
  /// The view's 3×4 projection matrix (world mm -> pixel (u, v), third row scaled so that it
  /// gives the depth along the principal axis in mm, positive in front of the source), for
  /// the ring fit; all zero when unknown.
  Mat34 projection = Mat34::Zero();
};

/// Tuning of the detector; defaults are the values verified on the phantom suite
/// (docs/imaging.md).
struct DetectionParams {
  double band_factor = 1.35;        ///< mask half-width = band_factor · max stent radius (+2 px)
  int frangi_scales = 3;            ///< sigmas from 0.35·w to 0.7·w, w = apparent wire width
  double frangi_beta = 0.5;
  double frangi_gamma = 0.04;       ///< in units of the background-normalised intensity
  double hysteresis_low_ratio = 0.4;  ///< low threshold = ratio · high (Otsu) threshold
  double min_component_mm = 2.0;    ///< drop wire-map components shorter than this (object mm)
  double fit_scale_range = 0.08;    ///< allowed axial stretch of the device along the centerline
  double max_boundary_density = 0.3;  ///< wire density at a split, relative to the stents' own,
                                      ///< above which merged neighbours count as overlapping
  double max_continuity_fraction = 0.1;  ///< a stent whose wire pixels were more than this
                                        ///< often attributed by continuity alone (a front
                                        ///< arc over a neighbour's back arc) is not observed
  double min_wire_fraction = 0.15;  ///< a stent needs this fraction of its expected wire pixels
  double end_band_fraction = 0.2;   ///< part of the stent's projected height used at each end
                                    ///< to measure d_p and d_d
  /// A marker blob is assigned to an expected marker only within this distance (object mm)
  /// of its predicted position. Prediction errors: the deployed height differs from the
  /// unloaded one by ≲ 10 % (≤ 0.75 mm at a ring's end), the hull barycenter is ≲ 0.2 mm off
  /// the ring's centre, weak perspective over the ring's depth ≲ 2 % of its radius
  /// (0.3 mm); 1.5 mm covers their sum and stays below half the closest spacing of two
  /// markers of one device (a 6 mm fenestration's 4 rim markers are 4.2 mm apart).
  double marker_match_mm = 1.5;
  /// A stent's marker with no round blob, where ≥ 3 of its markers are found, may be a
  /// stretched maximum within half the reach of its corrected prediction (markers.hpp
  /// detect_markers, assign_markers): a marker at a strut's end under a vertebra's edge.
  bool stretched_markers = true;
  /// Two markers sharing one blob are placed by the blob's own shape (its wide centroid ±
  /// half the separation its covariance shows along their predicted direction) instead of
  /// its centre ± half their predicted separation (markers.hpp assign_markers).
  bool marker_pair_shape = true;
  /// Which blob is which marker is decided from the stent's fitted 3D ring pose (full
  /// perspective, the twist known up to the ring's symmetry: RingFit::marker_candidates_px)
  /// instead of its 2D pose's weak perspective, whose twist is searched anew; the pose check
  /// ("its markers lie … px off") keeps the 2D pose (markers.hpp assign_markers). With the
  /// limb sized to its iliac, bifurcated-20 s30's two neighbouring markers, 16 px apart, were
  /// given the wrong blobs (2 of 4 found) and low-dose s19's a wire crossing 11.9 px from its
  /// marker (a false marker); both right now. On the 240 phantom cases of seeds 1–48, as the
  /// presets draw them and with the limb-sized iliac, no other row changed.
  bool markers_from_ring_pose = true;
  /// Ring-model fit (ring_fit.hpp) after the separation, when the context has the device's
  /// wire and the view's projection: each stent's wire is then what its fitted ring explains.
  bool ring_fit = true;
  /// A main ring fitted loosely where the lumen narrows or widens across it (the distal ring in
  /// its neck, a ring where the neck opens into the sac) is searched again with each row's
  /// radius bounded by the lumen over its own half of the ring, not the middle radius by the
  /// lumen at its centre, and that fit taken where it costs at most 4/5 of the first
  /// (ring_fit.cpp search): a coned ring's wide row reaches past the centre's lumen (tube
  /// s20 ring 7: rows 12.3 and 9.4 mm in 13.9 mm of lumen at its proximal end and 10.5 at
  /// its centre; its d_p 6.5 % narrow, coned 0.7 %). On the 215 phantom cases of seeds 1–43
  /// it also gives bifurcated-20 s36 ring 6, oblique s16 ring 2, low-dose s12 2 -> 4 rings,
  /// and tube s40 ring 7's d_p 3.1 -> 1.2 % narrow; no case fails a figure it met before.
  bool coned_fits = true;
  double ring_reach_px = 2.0;   ///< a wire pixel within this (+ half a wire width) of a fitted ring's wire can be its
  double ring_margin_px = 1.0;  ///< ... if at least this much nearer to it than to any other ring's
  double ring_grow_mm = 2.0;    ///< its wire is followed this far (object mm) past the reach of the model
  /// Fraction of the fitted model's wire on wire no other ring explains to trust the fit (a
  /// ring whose model fits only part of the wire may hold another stent's wire or miss its own).
  double min_ring_on_wire = 0.9;
  /// The model's projected centre is the barycenter where the fit is this good: mean
  /// truncated squared distance (px²) at most max_ring_cost_px2 (rms ≤ 0.45 px: the model's
  /// wire within the 2–3 px wire band all along; on the fixture seeds 1–3 the fits found
  /// 2–5 px off cost ≥ 0.24 px², the right ones ≤ 0.2 — but at seed 6 two fits 4.6–5.6 px
  /// off cost 0.13–0.16, which spacing_slack_mm catches) and this fraction on its own wire.
  /// A looser fit gives the measures too where its model is at least as wide at both ends as
  /// the hull of its wire pixels (docs/imaging.md, "Measures from the model").
  double max_ring_cost_px2 = 0.2;
  /// A ring's fitted centre may sit this far (mm, along the axis) off the place its two
  /// neighbours' fits and the device's spacing give it (deployed spacing within 0.17 mm of
  /// the sewn one on the phantoms; fits on the wrong struts were 1.1–1.4 mm off).
  double spacing_slack_mm = 0.75;
  /// ... twice that for a main ring whose model lies on its wire all along (fit cost at
  /// most this, px²). Measured in session 14 on the 480 phantom cases of seeds 1–48 (as the
  /// presets draw them and with the limb-sized iliac): every main ring the spacing check
  /// refused at the end was on its truth (8 rings, 0.10–0.58 px off); the 5 of them at
  /// ≤ 0.01 px² sat 0.8–1.2 mm off their place (oblique s16 rings 2–3 in the sac, s31 ring 3,
  /// s45 ring 3). The main rings known fitted off their truth within such a distance cost
  /// more: fenestrated s22 ring 4, 0.17 px² at 1.4 mm (5.4 px off), bifurcated-20 s9 ring 4,
  /// 0.13 px² (3.2 px off). Not the legs' rings, whose one shape fits a neighbour's wire as
  /// closely (oblique s21 ring 11 limb-sized: 0.04 px², 3.1 px off, −0.8 mm).
  double very_close_fit_cost_px2 = 0.05;
  /// Legs' rings are observed only where their leg's chain of fits vouches for them
  /// (ring_checks.hpp vouch_leg_rings) and their fit is close (max_ring_cost_px2; their
  /// model gives their measures): the chain from the leg's end must hold at least this many
  /// trusted fits ...
  int leg_chain_min_rings = 3;
  /// ... each this far (mm) at most from the device's spacing to the next: a ring off by a
  /// whole index is a spacing (7.5–8.5 mm) off, or on the same wire as its neighbour ...
  double leg_chain_slack_mm = 2.0;
  /// ... none of them sewn beside the other legs' rings along the branches — more than this
  /// fraction of its sewn height within their reach (the legs' proximal rings lie side by
  /// side in the aorta: there a fit may lie on the other leg's wire, and the other leg's fits
  /// are not trusted to say where it is). A ring sewn mostly beyond their end is left to the
  /// image checks (no other branch's ring over it, the chain's spacing): on bifurcated-28-20
  /// the ipsilateral ring 10, 3.0 of its 7.0 mm beside the gate's last ring. Measured in
  /// session 15 against the former whole-ring rule (a ring within 2 mm of their reach
  /// beside): on the 240 phantom cases of seeds 1–48, 10 more ring 10s observed, 0.00–0.32 px
  /// and −0.4 … +1.2 % off their truth, no other row changed; with the former presets' narrow
  /// iliac (patches/narrow-iliac.json) one more on the 240 (bifurcated-20 s33: 1.17 px, within
  /// 1.1 %; its case's mean 0.27 px), no other row changed.
  double leg_beside_max_fraction = 0.5;
  /// ... and beyond the last fit at most this fraction (of the wire in that ring's own band)
  /// of wire no fitted model explains (a chain fitted a ring short of the leg's end).
  double leg_end_unexplained_max = 0.25;
  /// ... and its own fit closer than a main ring's (max_ring_cost_px2): a leg's rings have
  /// one shape and, pressed into an iliac, touch (oblique s26 ring 13, its limb 67 % wider
  /// than its iliac: 0.20 px², 1.4 px off its truth, 7 % of its pixels its neighbours').
  double leg_max_ring_cost_px2 = 0.15;
  /// A main ring with another branch's rings over it (the distal ring around the legs'
  /// gates) has its wire cut to its model, so no hull checks its model there: it is trusted
  /// only up to this fit cost (px²), and measured by its model. Measured in session 14 on the
  /// 480 phantom cases of seeds 1–48 (as the presets draw them and with the limb-sized
  /// iliac): every such ring refused at 0.25–0.67 px² — 11 of them — had its model within
  /// 0.84 px of its truth and both end widths within 2.5 %; at 0.81 and 1.19 px², d_d −4.7
  /// and −8.2 %; session 11's bifurcated-20 s9 at 0.74 px², 7–10 % narrow. Twice the close
  /// bound, well below 0.74.
  double under_branch_max_ring_cost_px2 = 0.4;
  /// A leg's ring so vouched for is measured by its model deformed onto its wire, and
  /// observed only where that and its rigid model agree: both diameters within this fraction
  /// (the issue's own 3 %) ...
  double leg_measure_agreement = 0.03;
  /// ... and the two centres within this (px). On the 114 bifurcated-family cases of seeds
  /// 1–38 (limb sized to its iliac; measured with the leg's cost bound at 0.2 px²) 128 of 155
  /// vouched leg rings agree, every one within 3 % and 2 px of its truth; of the 27 that do
  /// not, 5 were > 3 % off.
  double leg_center_agreement_px = 0.5;
  /// A ring refused for its fit (off its wire, off its place, beside its line) whose
  /// neighbours on its branch are trusted is fitted anew where their fits and the device's
  /// spacing put it, held within 0.2 × its height of that place, and observed if that fit
  /// passes every check (legs of bifurcated devices excepted: their rings are not trusted).
  /// On the phantoms the refused main rings were mostly fits slid 4–28 px onto a neighbour's
  /// wire or part of their own struts; refitted so, 12 of them came out within 0.82 px.
  bool refit_between_neighbours = true;
  /// Before those refits, a main ring refused for too little of its model on its own wire
  /// is refitted where it is on the faint wire, and taken where that fit is close and in
  /// place (ring_checks.hpp refit_refused_in_place): at low dose no ring of a branch may be
  /// trusted to start the refits from. On the 120 phantom cases of seeds 1–24: 44 taken,
  /// all within 0.85 px of their truth; low-dose s20 0 -> 3 of its 7 main rings, s18 3 -> 6.
  bool refit_refused_in_place = true;
  /// ... and, where that refit is refused, once more on every pixel above the hysteresis'
  /// low threshold (connected to a strong one or not, straight or not), trusted only where
  /// it fits closely (max_ring_cost_px2): low dose loses faint struts from the wire map, and
  /// the line filter strings struts of neighbouring rings seen obliquely into one "line".
  /// On the phantoms: 8 more rings, every one within 0.5 px (oblique s2, s3; low dose).
  bool refit_on_faint_wire = true;
  /// ... where such a refit on the faint wire is trusted: its cost at most this (px²) and
  /// min_ring_on_wire_for_center on its own wire (under the legs' rings: max_ring_cost_px2).
  /// The faint wire holds noise pixels, so a slightly looser fit than on the wire map is still
  /// on its ring. Measured on the 80 cases of seeds 1–16 (faint-wire refits with ≥ 90 % on
  /// their own wire): every refit at 0.20–0.27 px² lay within 0.35 px of its truth (6, all
  /// low dose), the cheapest ones off their ring (1.1–2.8 px) cost 0.44–0.51 px²; in session
  /// 5 one 2.1 px off cost 0.32 px². 0.25 keeps clear of that one.
  double max_faint_refit_cost_px2 = 0.25;
  /// A ring placed by neighbours on one side only (the chain's straight line extrapolated)
  /// whose refits there are refused is refitted once more on the faint wire at the same place
  /// along the chain but at its first fit's offset across it: the device bends where the
  /// legs' gates open (bifurcated-20 s5 ring 6: 8.7 px across the line, beyond the refit's
  /// 2 mm hold; refitted so, 0.5 px from its truth). It must pass every check as well.
  bool refit_beside_chain = true;
  /// A trusted ring whose fit is loose (above max_ring_cost_px2) is refitted where it is on
  /// the faint wire too, and takes that fit where it is close (ring_checks.hpp
  /// tighten_loose_fits): low-dose diameters 7.6 -> 5.4 %, 8.4 -> 3.7 %, 4.6 -> 1.2 %.
  bool tighten_loose_fits = true;
  /// A trusted ring more than half the spacing slack off the middle of its two trusted
  /// neighbours is refitted from that middle, and takes the refit where it is a close fit
  /// costing less, within the slack (ring_checks.hpp refit_off_middle). On the 120 phantom
  /// cases of seeds 1–24: 54 such rings, 5 refitted: fenestrated s22 ring 4 5.4 -> 0.24 px
  /// off its truth, the other 4 within 0.04 px of their earlier error.
  bool refit_off_middle = true;
  /// A main ring whose fitted pose puts all its expected markers' centroid more than half the
  /// assignment's reach off the centroid of the blobs around them is refitted where they put
  /// it, and its loose neighbours placed anew from it (ring_checks.hpp refit_by_markers). On
  /// the 145 phantom cases of seeds 1–29 it is taken once, oblique s27 ring 0 (15.6 -> 0.2 px
  /// off its truth; ring 1 then 22.8 -> 0.2 px), and tried nowhere else.
  bool refit_by_markers = true;
  /// Where no place along its line that the wire offers a chain has the chain's markers on
  /// blobs, every place along the line is tried for the markers alone, and one with at least
  /// half of them on blobs and 2 more than anywhere more than half a spacing from it places
  /// the chain (ring_fit.cpp place_by_markers_alone). On the 240 phantom cases it is taken on
  /// oblique s27 only (ring 0 and 1 then fitted where they are, its worst misassigned wire
  /// 3.7 -> 0.3 %); with the limb sized to its iliac on oblique s3 too (the wire's best place
  /// 88 mm off, over the limb's wire: 0 -> 4 main rings observed) and s27.
  bool place_by_markers_alone = true;
  /// Last, a main ring still refused only for too little of its model on its own wire is
  /// trusted where its fit is very close — at most overlap_close_fit_cost_px2, below the
  /// 0.13 px² of the cheapest fit found off its ring (max_ring_cost_px2) — with at least
  /// overlap_close_fit_on_own_wire of it on its own wire, and its spacing then checked. Its
  /// model measures it and its wire is cut to its model (as for a close fit): a ring seen
  /// foreshortened over its neighbours in a sac lies on every part of its wire, but where
  /// their struts cross or run beside its own the wire counts as theirs (oblique s14 ring 2:
  /// 0.03 px², 88 % on its own wire, 0.8 px off its truth; refitted in place and between its
  /// neighbours, 88–89 %). On the 165 phantom cases of seeds 1–33 it is taken there only: no
  /// other refused main ring fits within 0.10 px² (the next, 0.31 px²).
  double overlap_close_fit_cost_px2 = 0.10;
  double overlap_close_fit_on_own_wire = 0.85;
  /// A trusted loose fit whose rigid model does not span its wire (the rings the hull of
  /// their pixels measured until session 7: a ring pressed irregular, tilted apex by apex —
  /// tube distal rings pressed into the narrowing, low-dose rings with struts missing) is
  /// deformed apex by apex onto its own wire pixels (ring_deform.hpp), and the deformed
  /// wire gives the barycenter (its centroid) and the diameters (its end widths). Measured on
  /// the 80 cases of seeds 1–16: 21 such rings, barycenter error mean 1.54 -> 0.47 px and
  /// worst 5.3 -> 1.0 px (tube s15's distal ring), worst diameter 9.3 -> 1.9 % (low-dose s2
  /// ring 1: 0.8 %); 4 of the 21 came out 0.2–0.3 px worse, none beyond 1.0 px.
  bool deform_loose_fits = true;
  /// ... but not where the deformed wire is wider, at either end, than the unloaded ring
  /// (its diameter × the ring's px/mm) by more than this fraction: a deployed ring is never
  /// wider than its unloaded self, so that width is clutter the deformed model followed (low-
  /// dose s35 ring 2: the hull of its grown wire on a vertebra's pedicle edge, the deformed
  /// d_d 1.037 × the unloaded ring, 1.3 px and 5.0 % off its truth). Then the rigid model
  /// measures the ring, held at most as wide as the device (there 0.25 px and 0.8 %). On the
  /// 190 phantom cases of seeds 1–38 the rings measured right by their deformed models are
  /// at most 1.013 × their unloaded width (perspective across the ring's depth).
  double max_deformed_over_unloaded = 0.025;
  /// A loose model deformed onto its wire, at an end where its hull is wider than the rigid
  /// model (the wire reaches beyond it), measures that end at least as wide as the rigid
  /// model. Measured in session 14 on the 98 main rings measured by their deformed models on
  /// the 380 phantom cases of seeds 1–38 (as the presets draw them and with the limb-sized
  /// iliac): three came out more than 1 % narrower than their rigid model at such an end —
  /// limb-sized low-dose s27 ring 2, d_p −5.8 % off its truth (rigid −2.0 %); low-dose s32
  /// ring 4, −1.8 % (rigid +0.6 %); s24 ring 4, −0.3 % (rigid +1.1 %).
  bool deformed_no_narrower = true;
  /// A branch whose wire fits as well a whole number of stents along its centerline is
  /// placed by its radio-opaque markers: blobs within this (object mm) of where the markers
  /// would be (ring_fit.hpp). Wider than marker_match_mm: the twist is searched on a 5° grid
  /// and the ring's pose is the start's (centerline axis, lumen radius), ≲ 1 mm off along
  /// the axis; far below the ≥ 7 mm a whole spacing moves them.
  double marker_anchor_mm = 2.5;
  /// A leg's end ring that is not observed keeps the one marker the device puts on it (the
  /// contralateral gate's end ring of bifurcated-28-20, the clinical landmark for its
  /// cannulation): the strongest blob no observed stent took, among the device's marker count
  /// of strongest blobs, within the ring's radius + height of its ring fit. The stent stays
  /// not observed (StentObservation::markers_px without a barycenter).
  bool markers_of_unobserved_leg_ends = true;
  /// ... and not farther back (proximal) along the fit's axis than this many ring heights
  /// from the fit's centre: the marker is sewn at the ring's distal apices (h/2 distal of its
  /// centre), and the chain scan's fits of that ring are about a ring height off at worst
  /// (measured in session 15 on the 480 phantom cases: the 281 right markers −6.1 … +10.9 mm
  /// along the axis; the one blob that was not the marker, a wire crossing at low dose where
  /// the marker was too faint for a blob, −12.3 mm).
  double leg_end_marker_back_heights = 1.5;
  double min_ring_on_wire_for_center = 0.9;
};

/// What gave a stent's barycenter, hull and diameters.
enum class Measures {
  hull,            ///< its wire pixels' convex hull (the method's definition)
  model,           ///< the fitted ring model's projected wire (a close fit, or one spanning its wire)
  deformed_model,  ///< that model deformed apex by apex onto its wire (DetectionParams::deform_loose_fits)
};

/// Per-stent result. When `observed` is false, `reason` says why and the geometry is empty.
struct StentObservation {
  int stent_index = -1;
  bool observed = false;
  std::string reason;               ///< "" when observed
  std::vector<Vec2> hull_px;        ///< convex hull of the wire pixels, counter-clockwise
  /// 2D barycenter. Where a ring model gives the measures (model_wire_px not empty): the
  /// projection of the fitted model's barycenter (its wire centroid; the deformed wire's
  /// centroid for a deformed model), which is what Stage 1 needs. Else the area centroid of
  /// the hull polygon (the method's definition), which deviates from the projected wire centroid by the hull's asymmetry: a rotated Z-ring's
  /// hull is a trapezoid with parallel sides a, b (the apex sets' widths) and height h, whose
  /// centroid sits h·(a−b)/(6(a+b)) towards the wider end.
  Vec2 barycenter_px = Vec2::Zero();
  Vec2 axis_direction_px = Vec2::Zero();  ///< unit, projected stent axis, proximal -> distal
  double proximal_diameter_px = 0.0;  ///< apparent width across the axis at the proximal end,
  double distal_diameter_px = 0.0;    ///< wire centre to wire centre, pixels
  Vec2 proximal_center_px = Vec2::Zero();  ///< middle of the measured proximal chord
  Vec2 distal_center_px = Vec2::Zero();
  std::vector<Vec2> wire_pixels_px;   ///< centres of its wire-map pixels
  /// The fitted ring model's projected wire (ring_fit.hpp), in wire order, where the model
  /// gives the barycenter, hull and diameters (a close fit, or a looser one spanning the
  /// ring's wire, DetectionParams::max_ring_cost_px2; deformed onto its wire, for a looser
  /// one that does not: `measured_by`); empty otherwise (then they come from the wire
  /// pixels' hull, the method's definition).
  std::vector<Vec2> model_wire_px;
  Measures measured_by = Measures::hull;
  std::vector<Vec2> markers_px;       ///< sub-pixel marker centres assigned to it (also to a leg's end ring not observed: DetectionParams::markers_of_unobserved_leg_ends)
  /// For each of markers_px, the index of the expected marker it was matched to
  /// (ExpectedStent::marker_positions_mm), or −1 when only the count was known.
  std::vector<int> marker_indices;
  int markers_expected = 0;           ///< markers the device puts on it (found: markers_px.size())
};

/// Finds every stent of the context in `view`. Returns one observation per expected stent,
/// in device order. Throws evar::Error for input that cannot be processed at all (empty
/// image, size different from the camera's detector, non-finite pixels, inconsistent
/// context); a stent that cannot be found or separated gets observed = false and a reason.
/// Markers: with expected positions, each observed stent's markers are projected with its
/// detected 2D pose (barycenter, axis, apparent radii, tilt of the centerline) for the
/// twist about its axis (and mirror/tilt sense) that best explains the blobs, every blob
/// goes to the nearest predicted marker within marker_match_mm, one blob per marker, and
/// blobs near no predicted marker are rejected as false positives.
std::vector<StentObservation> detect_stents(const Image2D& view, const DetectionContext& context,
                                            const DetectionParams& params = {});

}  // namespace evar::imaging
