#pragma once
// Builds the DetectionContext of a view from what is known before the image is read: the
// device (stents per branch, order, positions, heights, diameters, wire lengths, markers),
// the lumen centerline of the case and the view's camera. Used by `evardeploy detect` and by
// the reconstruction pipeline.
#include <optional>
#include <string>

#include "carm/camera.hpp"
#include "core/mesh.hpp"
#include "device/device.hpp"
#include "imaging/detection.hpp"

namespace evar::imaging {

/// Context for a view of `width_px` × `height_px` pixels (the camera's detector: the view
/// read later must have this size). Every centerline path is projected with `camera`
/// (pixel, px per mm at the point's depth = fx / depth) and parameterised by its 3D arc
/// length. The camera's principal point must lie in the central part of the detector
/// (check_principal_point: with a bare projection matrix the detector size is the image's,
/// and this is what tells an image of the wrong size). Branch `main` (or the first branch if none has that id) is branches[0]; a
/// stent's position_mm is its branch start projected on the main branch's axis plus
/// center_mm times the cosine between its branch and the main one. Throws evar::Error for
/// an empty centerline, a centerline point behind the source, or a non-positive size;
/// `where` prefixes the messages (e.g. "case.json: views[0]").
DetectionContext build_detection_context(const device::Device& device, const Centerline& centerline,
                                         const carm::Camera& camera, int width_px, int height_px,
                                         const std::string& where = "build_detection_context");

/// Throws evar::Error (prefixed by `where`) unless the principal point of `camera` lies
/// within the central 40 % of a `width_px` × `height_px` detector (|c − centre| ≤ 0.2 ×
/// size per axis). A C-arm's central ray meets its detector within a few % of the centre;
/// an image twice or half the size the matrix was made for puts it 0.25 or 0.5 × size off.
void check_principal_point(const carm::Camera& camera, int width_px, int height_px, const std::string& where);

/// Throws evar::Error (prefixed by `where`) unless focal length × pixel pitch equals the
/// source-to-detector distance (both in mm) within 2 % — when both are given: a matrix
/// made for a binned or resized image has another focal length in pixels. (2 %: SID and
/// pitch are reported to ~0.1 %; any resampling worth the name changes the scale more.)
void check_focal_length(const carm::Camera& camera, std::optional<double> pixel_pitch_mm,
                        std::optional<double> source_to_detector_mm, const std::string& where);

}  // namespace evar::imaging
