#pragma once
// Internal: removes from a wire map the straight dark lines that cannot be stent wire — the
// edges of vertebral end plates, table or collimator edges — before the stents are
// separated. A stent's wire is made of struts no longer than the stent's own
// sqrt(height² + diameter²) (a strut is a chord of the stent's cylinder between its two
// apex rows); a straight run longer than that is something else. Such lines also join the
// wires of neighbouring stents into one component, which the separation reads as merged
// rings.
#include <vector>

#include "imaging/detection.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {

struct LineLimits {
  double any_direction_px = 0.0;  ///< longer straight runs go whatever their direction
  double across_axis_px = 0.0;    ///< runs within 20° of the stent axis' normal go from this length
  double min_area_px = 0.0;       ///< components left smaller than this go too (line fragments)
};

/// Erases from `map.wire` the pixels of straight runs longer than `limits.any_direction_px`,
/// or longer than `limits.across_axis_px` and within 20° of the normal to the nearest
/// projected centerline line (`paths`). A stent's strut rises from one apex row to the next:
/// seen from any side it is steeper than its true angle to the circumference (≥ 45° for
/// the devices here; a view tilted by α flattens tan by cos α), and its rounded apices
/// and sinusoid crests fit a 2 px wide straight band over ~10 px only, so a long run across
/// the axis is an end-plate edge. The pixels within 2 px of the run and oriented within 20°
/// of it go (a wire crossing the line keeps its pixels), 4 px past the run's ends too
/// (`across_axis_px` past them for runs across the axis: end-plate edges cross the whole
/// band and their faded ends beside a side wire would widen the hull); then
/// `map.component` is relabelled (8-connected) and components left smaller than
/// `limits.min_area_px` (the line's fragments) are dropped. Returns the pixels erased.
int remove_long_lines(WireMap& map, const std::vector<ProjectedPath>& paths, const LineLimits& limits);

}  // namespace evar::imaging
