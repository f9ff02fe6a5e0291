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
//                   "measured_by": "hull" | "ring model" | "deformed ring model",
//                   "markers_expected": m } ] }
// marker_indices[k]: the device marker (own markers, then each fenestration's) that
// markers_px[k] is, −1 when the context gave only the count; markers_expected: how many the
// device puts on the stent (written for every stent, observed or not); measured_by: what
// gave the barycenter, hull and diameters (StentObservation::measured_by; added in session
// 7, an optional key that version-1 readers may ignore: the hull is the method's definition,
// a ring model's centre is the projected wire centroid Stage 1 back-projects). Since
// session 15 a stent "not observed" may carry "markers_px" and "marker_indices" too: a leg's
// end ring whose marker was found (DetectionParams::markers_of_unobserved_leg_ends), a
// landmark without measures — optional keys, version 1 unchanged.
#include <string>
#include <vector>

#include "imaging/detection.hpp"

namespace evar::imaging {

/// The JSON name of a Measures value ("hull", "ring model", "deformed ring model").
const char* measures_name(Measures m);

/// Writes the detections to `path`. Throws evar::Error if the file cannot be written.
void write_detections_json(const std::string& path, const std::string& image, int width_px, int height_px,
                           const std::vector<StentObservation>& observations);

}  // namespace evar::imaging
