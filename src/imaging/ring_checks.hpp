#pragma once
// Internal: whether a fitted ring model is trusted, and the second chance of the refused
// ones. A fitted ring is trusted when its model lies on its own wire, in view, near its
// centerline or fitting closely (ring_status) and at the device's spacing between its
// neighbours (refuse_off_spacing); a ring refused for its fit is fitted anew where its trusted
// neighbours and the device's spacing put it (refit_between_neighbours, with
// ring_fit.hpp's refit_ring_at).
#include <string>
#include <vector>

#include "imaging/detection.hpp"
#include "imaging/ring_fit.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {

/// Whether the fit is close: mean truncated squared distance at most `max_cost_px2`
/// (default max_ring_cost_px2) and at least min_ring_on_wire_for_center of its model on its
/// own wire. A close fit's model gives the ring's measures; some places trust only a close fit.
inline bool fits_closely(const RingFit& f, const DetectionParams& params, double max_cost_px2 = -1.0) {
  return f.cost <= (max_cost_px2 >= 0.0 ? max_cost_px2 : params.max_ring_cost_px2) &&
         f.on_own_wire >= params.min_ring_on_wire_for_center;
}

/// Why a fitted ring is not trusted, or "" (then it is observed, unless its device check
/// refuses it later).
std::string ring_status(const RingFit& f, const DetectionParams& params);

/// The graft holds its rings at the device's spacing (deployed truth: 12.33–12.61 mm for
/// 12.5 mm sewn): a ring fitted along its axis off the middle between its two trusted
/// neighbours' fits by more than spacing_slack_mm (twice that for a ring refitted from its
/// place that came back onto its first fit: RingFit::back_from_its_place) sits on part of
/// its struts or on a neighbour's (measured at seeds 6: 0.13–0.16 px², 97–100 % on its own wire, 4.6–5.6 px
/// off). Each ring is judged against its neighbours as they stood before (no cascade within
/// one call). Sets the status of those rings; returns how many.
int refuse_off_spacing(const DetectionContext& ctx, const std::vector<RingFit>& fits, const DetectionParams& params,
                       std::vector<std::string>& status);

/// A ring refused for its fit (off its wire, off its place, beside its line) next to trusted
/// neighbours is fitted anew where they and the device's spacing put it, held within
/// 0.2 × its height (refit_ring_at), and observed if that fit passes every check the first
/// one had to, its spacing included (with `status`, per stent, updated for those it rescues).
/// Repeated while rings are rescued: a rescued ring places
/// the next. Legs of bifurcated devices are not (their rings are not trusted). Rings with
/// `needs_close_fit` (under another branch's rings) must fit closely, and keep the other
/// branches' untrusted wire. The attempts: at that place on the wire map, then on the faint
/// wire, then (placed from one side only, DetectionParams::refit_beside_chain) on the faint
/// wire at the first fit's offset across the chain. Returns how many rings it rescued.
/// Why: most refused main rings were not rings the model cannot follow but fits that slid
/// 4–28 px onto a neighbour's wire or part of their struts (measured on seeds 1–7).
int refit_between_neighbours(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params,
                             double near_px, const std::vector<char>& needs_close_fit, std::vector<RingFit>& fits,
                             std::vector<std::string>& status);

/// A main-branch ring refused because too little of its model lies on its own wire (below
/// min_ring_on_wire; not under another branch's rings) fitted anew where it is — held within
/// 0.2 × its height of its fitted centre — on the faint wire (refit_ring_at with the wire
/// map's low threshold), on the wire the trusted rings and the other branches' leave. Taken
/// where it passes ring_status, fits closely within max_faint_refit_cost_px2 and sits within
/// half the spacing slack of the first fit along its axis; the spacing check follows (the
/// caller's). Returns how many were taken.
/// Why: at low dose the wire map loses struts of every ring of a branch, and the refits
/// between neighbours need a trusted one to start from (low-dose s20: all 7 main rings
/// fitted within 1.3 px of their truth at 59–95 % on their own wire, none observed).
int refit_refused_in_place(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params,
                           double near_px, const std::vector<char>& needs_close_fit, std::vector<RingFit>& fits,
                           std::vector<std::string>& status);

/// A trusted main ring between two trusted neighbours, fitted more than half the spacing
/// slack off their middle (the device's spacing; within the slack, or refuse_off_spacing
/// would have refused it), fitted anew from that middle (held within 0.2 × its height, on
/// the wire map less the trusted rings' and the other branches' wire), and the refit taken
/// where it passes ring_status, fits closely, costs less than the first fit and sits within
/// the slack of the middle: the same objective's better minimum. Not for rings under
/// another branch's (`needs_close_fit`). Returns how many were refitted.
/// Why: a ring fitted on part of its struts can sit within the slack, the 3D middle being
/// off by its neighbours' depth errors (fenestrated s22 ring 4: 0.17 px², 99 % on its own
/// wire, 5.4 px proximal of its truth, −0.58 mm off the middle; refitted 0.01 px², +0.62 mm,
/// 0.24 px from its truth).
int refit_off_middle(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params, double near_px,
                     const std::vector<char>& needs_close_fit, std::vector<RingFit>& fits, const std::vector<std::string>& status);

/// A trusted ring fitted loosely (above max_ring_cost_px2: its measures are then its
/// hull's or a loose model's) fitted anew where it is (held within 0.2 × its height of its
/// fitted centre) on the faint wire (refit_ring_at with the wire map's low threshold), on the
/// wire the trusted rings and the other branches' leave. Taken where it passes ring_status,
/// fits closely and sits within half the spacing slack of the first fit along its axis, or,
/// farther from it, within half the slack of where its close trusted neighbours and the
/// device's spacing put it while the first fit lies beyond the slack from there; then the
/// model gives the measures. Main-branch rings only. Returns how many were taken.
/// Why: a loose fit is loose mostly because the wire map lost faint struts (low dose) or
/// the line filter took some; its hull then holds noise or misses wire (low-dose s1, s4, s8:
/// diameters 7.6, 8.4, 4.6 % off with the hull; 5.4, 3.7, 1.2 % refitted).
int tighten_loose_fits(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params, double near_px,
                       std::vector<RingFit>& fits, const std::vector<std::string>& status);

/// Where a main-branch stent's markers say its ring model is not. For a stent with ≥ 3
/// expected markers (ExpectedStent::marker_positions_mm) set around its axis (their
/// centroid on it, so that its image does not depend on the twist, which the wire's
/// symmetry leaves open): when exactly that many `blobs` lie within twice the assignment's
/// reach r (DetectionParams::marker_match_mm × px/mm) of the circle of the markers its
/// fitted 3D pose predicts, the offset from the predicted markers' centroid to theirs is the
/// image shift of the ring's centre. Beyond r/2 the ring is fitted anew from its centre
/// moved by that shift (across the ray), held within 0.2 × its height (refit_ring_at), on
/// the wire the trusted rings and the other branches' leave; taken where it passes
/// ring_status, fits closely and its markers' centroid then lies within r/2 of the blobs'.
/// Its chain neighbours that fit only loosely are then refused ("its place is not
/// checked"), so that the refits between neighbours (the caller's) place them anew from
/// it. Returns how many were taken.
/// Why: a strongly tilted, foreshortened neck overlaps its rings in projection, and a
/// chain of fits slid a ring onto its neighbour's wire stays consistent with itself
/// (oblique s27: rings 0–2 fitted 15.6–22.8 px off their truth, ring 0's 4 markers found
/// 9.0 px off its pose's; refitted from their truth centres the three rings fit within
/// 0.3 px at 0.05–0.15 px²).
int refit_by_markers(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params, double near_px,
                     const std::vector<Vec2>& blobs, std::vector<RingFit>& fits, std::vector<std::string>& status);

/// A main ring refused for too little of its model on its own wire alone (its ring_status
/// with min_ring_on_wire lowered to overlap_close_fit_on_own_wire is clean) whose fit costs
/// at most overlap_close_fit_cost_px2 is trusted (`status` cleared), then refused again where
/// it is off its spacing (refuse_off_spacing). Returns, per stent, whether it was so trusted
/// and still is. Why: a ring foreshortened over its neighbours in a sac lies on all its wire,
/// but the wire where their struts cross or run beside its own counts as theirs
/// (DetectionParams::overlap_close_fit_cost_px2).
std::vector<char> trust_overlapping_close_fits(const DetectionContext& ctx, const DetectionParams& params,
                                               const std::vector<RingFit>& fits, std::vector<std::string>& status);

/// Which legs' rings (branches after the first) their leg's chain of fits vouches for: the
/// leg's rings have one shape, so a fit tells neither which ring of the leg it lies on nor,
/// alone, whether it slid onto a neighbour's struts (docs/imaging.md, "Legs"). Counted from
/// the leg's distal end — a leg's last ring is the only one with no ring of its own beyond
/// it — the chain is the run of its rings that are fitted and trusted (`status` empty), no
/// other branch's ring over them (`under_other_branch`: the trunk, where the two legs lie
/// side by side), each at the device's spacing from the next within
/// DetectionParams::leg_chain_slack_mm. It vouches for its rings when it holds at least
/// leg_chain_min_rings of them and no more than leg_end_unexplained_max of the wire beyond
/// the last fit (a ring's height past its distal apices, as wide as it) lies away from every
/// fitted model: a chain fitted a ring short of the leg's end leaves the last ring's wire
/// there. Returns, per stent, "" where vouched (main-branch stents too) or why not.
std::vector<std::string> vouch_leg_rings(const WireMap& map, const DetectionContext& ctx, const DetectionParams& params,
                                         double near_px, const std::vector<RingFit>& fits,
                                         const std::vector<std::string>& status,
                                         const std::vector<char>& under_other_branch);

}  // namespace evar::imaging
