#pragma once
// Internal: the wire pixels each fitted ring model explains (ring_fit.hpp fits them).
#include <vector>

#include "imaging/ring_fit.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {

/// The wire pixels (indices u + width·v) each fitted ring explains: those whose distance to
/// the ring's projected wire is at most `reach_px` and smaller by at least `margin_px` than
/// their distance to any other fitted ring's; then, along the wire (8-connected, breadth
/// first), the free wire pixels nearest to that ring and within `grow_px[ring]` of it (where
/// the ring's real shape is off the model's; 0 = not followed). `ambiguous` (optional) receives, per ring, the
/// pixels within reach of it that were left to no ring for want of that margin.
std::vector<std::vector<int>> assign_to_rings(const WireMap& map, const std::vector<RingFit>& rings,
                                              double reach_px, double margin_px, const std::vector<double>& grow_px,
                                              std::vector<std::vector<int>>* ambiguous = nullptr);

}  // namespace evar::imaging
