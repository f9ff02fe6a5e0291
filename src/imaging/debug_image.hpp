#pragma once
// The detection debug image: the view with, per observed stent, its wire pixels tinted,
// its fitted ring model's wire (thin, light), convex hull, barycenter, proximal/distal diameter chords, markers and index drawn over it
// (and the projected centerline lines), written as an 8-bit colour PNG.
#include <string>
#include <vector>

#include "core/image.hpp"
#include "imaging/detection.hpp"

namespace evar::imaging {

/// Writes the debug image of `observations` over `view` to `path` (.png). The view's grey
/// levels are stretched between its 1st and 99th percentiles. Throws evar::Error when the
/// file cannot be written.
void write_debug_image(const std::string& path, const Image2D& view, const DetectionContext& context,
                       const std::vector<StentObservation>& observations);

}  // namespace evar::imaging
