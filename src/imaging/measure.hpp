#pragma once
// Internal: per-stent measurements from its wire pixels — convex hull, hull area centroid,
// projected axis, apparent proximal/distal diameters.
#include <string>
#include <vector>

#include "core/types.hpp"
#include "imaging/detection.hpp"

namespace evar::imaging {

/// Convex hull of `points` (pixels), with positive shoelace area in (u, v)
/// (Σ u_i v_{i+1} − u_{i+1} v_i > 0: counter-clockwise for u right, v *up*; as the image
/// row axis points down, it looks clockwise on screen).
std::vector<Vec2> convex_hull(const std::vector<Vec2>& points);

/// Area centroid of a simple polygon (pixels). Falls back to the vertex mean for a
/// degenerate (zero-area) polygon.
Vec2 polygon_centroid(const std::vector<Vec2>& polygon);

/// Distance (pixels) from `p` to the polyline through `points` (closed: also the segment
/// from the last point back to the first); infinity for no points.
double distance_to_polyline(const Vec2& p, const std::vector<Vec2>& points, bool closed);

/// Length along the projected axis (pixels) of each end band of a ring whose projection
/// spans `length` along the axis and `width` across it, its axis tilted out of the image
/// plane by α (`sin_tilt` = sin α): the apex circle of an end projects as an ellipse whose
/// minor axis, along the projected axis, is width · sin α; the band holds that whole
/// ellipse plus `f` of the remaining (zigzag) height. Without the ellipse term the band of
/// a tilted ring would cut the apex ellipse near its tip, where its width changes fastest,
/// and see only its tip, a width that depends steeply on where the band stops (36 % off
/// between image and truth at 12° tilt); at the ellipse's centre the
/// width is at its maximum (the major axis, the end's projected diameter) and flat, so the
/// result barely depends on where the band stops. For α = 0 it is f · length.
double end_band_length(double length, double width, double f, double sin_tilt);

/// Fills hull, barycenter, axis, diameters and chord centres of `obs` from the stent's wire
/// pixel centres and their weights (vesselness); `sin_tilt` = sine of the stent axis' angle
/// out of the image plane (from the centerline). `axis_prior` (unit, proximal -> distal) is
/// the projected centerline direction. The barycenter is the hull's area centroid; the axis is the direction within ±20° of it across
/// which the hull is thinnest (a ring band is thinnest along its axis). Diameters: at each
/// end, the band of end_band_length() (from the wire centres at the proximal and distal
/// extremes and at the two sides), the distance across the axis
/// between the wire centres at the two extreme sides, across the direction within ±4° of
/// the axis normal that minimises it (the thinnest-hull axis is flat-bottomed for tilted
/// rings); the wire centre is the weighted mean across the outermost `wire_px` of wire.
void measure_stent(const std::vector<Vec2>& pixels, const std::vector<double>& weights, const Vec2& axis_prior,
                   double wire_px, double end_band_fraction, double sin_tilt, StentObservation& obs);

/// Apparent width across `axis` (unit) of a set of points in the end band (end_band_length
/// of their extents along and across `axis`, `sin_tilt` = sine of the axis' angle out of
/// the image plane) at the proximal (`distal` false) or distal end: max − min of the
/// coordinate across the axis. Used for the truth's projected wire (centerline points).
double end_width(const std::vector<Vec2>& points, const Vec2& axis, double end_band_fraction, bool distal,
                 double sin_tilt = 0.0);


/// What the device allows of an observed stent's measured geometry; "" if `obs` is
/// consistent with `expected`, else why not (the wrong wires were given to it, or some of its
/// own are missing). Apparent diameters (wire centre to wire centre): at most 1.1 × the
/// unloaded diameter × `px_per_mm` + one wire width (a deployed stent is not wider than
/// unloaded; ±2 % of perspective across its own depth) and at least 0.6 × it (a ring
/// squeezed to 60 % of what holds it is not deployed). Hull extent along the axis: at most
/// (strut · cos α + D · sin α) × `px_per_mm` × 1.1 + two wire widths, α the tilt
/// (`sin_tilt`), strut = sqrt(h² + (πD/8)²), the longest a Z strut of a ring with ≥ 4 peaks
/// can be — the height a radially compressed ring grows to. With `lumen_radius_mm` > 0 (the
/// widest lumen over the stent, mm) both diameter bounds use min(D, 2 · lumen radius): the
/// wall holds the deployed stent, and a self-expanding ring opens until it does (the
/// phantoms' tube rings pressed into the iliac reach 0.57 × D).
std::string check_against_device(const StentObservation& obs, const ExpectedStent& expected, double px_per_mm,
                                 double sin_tilt, double wire_px, double lumen_radius_mm = 0.0);

}  // namespace evar::imaging
