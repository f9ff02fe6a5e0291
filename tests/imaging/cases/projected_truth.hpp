#pragma once
// The truth of one stent as the detector should see it: its wire centerline, barycenter and
// axis (world, mm) projected with the view's camera. Header-only; shared by
// tests/imaging/test_rendered_views.cpp and the phantom-case suite.
//
// Truth projected diameters are measured the same geometric way as the detection
// (imaging::end_width, measure.hpp): in the frame of the projected truth axis at the
// projected truth barycenter, in each end band (end_band_length: the end's whole apex
// ellipse, whose extent along the axis is the width across it times sin α, α = the truth
// axis' angle to the plane perpendicular to the ray through the barycenter, plus
// end_band_fraction of the remaining height), the extent across the axis, max − min, of
// the projected truth wire centerline: the major axis of the end's projected apex ellipse,
// i.e. the end's diameter times the local magnification — what Stage 1 reads d_p, d_d as.
#include <cmath>
#include <vector>

#include "carm/camera.hpp"
#include "core/types.hpp"
#include "imaging/measure.hpp"

namespace evar::test {

struct ProjectedStentTruth {
  Vec2 barycenter_px = Vec2::Zero();  ///< the projected 3D barycenter
  Vec2 axis_px = Vec2::UnitY();       ///< unit projected axis, proximal -> distal
  double sin_tilt = 0.0;              ///< sine of the axis' angle out of the image plane
  double proximal_px = 0.0;           ///< apparent diameters, pixels (definition above)
  double distal_px = 0.0;
  std::vector<Vec2> wire_px;          ///< the projected wire centerline points
};

inline ProjectedStentTruth project_stent_truth(const carm::Camera& cam, const std::vector<Vec3>& points_mm,
                                               const Vec3& barycenter_mm, const Vec3& axis, double end_band_fraction) {
  ProjectedStentTruth t;
  t.barycenter_px = cam.project(barycenter_mm).pixel;
  t.axis_px = (cam.project(barycenter_mm + axis).pixel - t.barycenter_px).normalized();
  t.sin_tilt = std::abs(axis.normalized().dot(cam.back_project(t.barycenter_px).direction));
  std::vector<Vec2> centred;
  centred.reserve(points_mm.size());
  for (const Vec3& p : points_mm) {
    t.wire_px.push_back(cam.project(p).pixel);
    centred.push_back(t.wire_px.back() - t.barycenter_px);
  }
  t.proximal_px = imaging::end_width(centred, t.axis_px, end_band_fraction, false, t.sin_tilt);
  t.distal_px = imaging::end_width(centred, t.axis_px, end_band_fraction, true, t.sin_tilt);
  return t;
}

}  // namespace evar::test
