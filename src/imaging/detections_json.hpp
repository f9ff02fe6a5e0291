#pragma once
// The detections of one view as JSON ("evardeploy-detections/1"): for every stent in
// device order, its status and, when observed, its 2D geometry in pixels.
//
//   { "format": "evardeploy-detections/1", "image": "...", "width_px": W, "height_px": H,
//     "stents": [ { "index": 0, "status": "observed" | "not observed", "reason": "...",
//                   "barycenter_px": [u, v], "axis_px": [du, dv],
//                   "proximal_diameter_px": d, "distal_diameter_px": d,
//                   "proximal_center_px": [u, v], "distal_center_px": [u, v],
//                   "hull_px": [[u, v], ...], "markers_px": [[u, v], ...],
//                   "marker_indices": [j, ...], "wire_pixel_count": n,
//                   "markers_expected": m } ] }
// marker_indices[k]: the device marker (own markers, then each fenestration's) that
// markers_px[k] is, −1 when the context gave only the count; markers_expected: how many the
// device puts on the stent (written for every stent, observed or not).
#include <string>
#include <vector>

#include "imaging/detection.hpp"

namespace evar::imaging {

/// Writes the detections to `path`. Throws evar::Error if the file cannot be written.
void write_detections_json(const std::string& path, const std::string& image, int width_px, int height_px,
                           const std::vector<StentObservation>& observations);

}  // namespace evar::imaging
