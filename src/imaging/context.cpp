#include "imaging/context.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace evar::imaging {

void check_principal_point(const carm::Camera& camera, int width_px, int height_px, const std::string& where) {
  const Vec2 c = camera.principal_point_px();
  const Vec2 centre(0.5 * (width_px - 1), 0.5 * (height_px - 1));  // pixel centres run 0 .. size − 1
  const Vec2 half(0.2 * width_px, 0.2 * height_px);
  require(std::abs(c.x() - centre.x()) <= half.x() && std::abs(c.y() - centre.y()) <= half.y(), where,
          ": the camera's principal point (", c.x(), ", ", c.y(), ") px is not in the central 40 % of the ", width_px,
          " x ", height_px, " px image (u in [", centre.x() - half.x(), ", ", centre.x() + half.x(), "], v in [",
          centre.y() - half.y(), ", ", centre.y() + half.y(), "]): the image does not match the projection matrix "
          "(wrong size, cropped or resampled?)");
}

void check_focal_length(const carm::Camera& camera, std::optional<double> pixel_pitch_mm,
                        std::optional<double> source_to_detector_mm, const std::string& where) {
  if (!pixel_pitch_mm || !source_to_detector_mm) return;
  const double f = camera.focal_length_px().x(), sid = f * *pixel_pitch_mm;
  require(std::abs(sid - *source_to_detector_mm) <= 0.02 * *source_to_detector_mm, where, ": focal length ", f,
          " px × pixel_pitch_mm ", *pixel_pitch_mm, " = ", sid, " mm, but source_to_detector_mm is ",
          *source_to_detector_mm, " (expected equal within 2 %): the projection matrix is for another pixel grid");
}

DetectionContext build_detection_context(const device::Device& device, const Centerline& centerline,
                                         const carm::Camera& camera, int width_px, int height_px,
                                         const std::string& where) {
  require(width_px > 0 && height_px > 0, where, ": expected a positive detector size, found ", width_px, " x ",
          height_px);
  check_principal_point(camera, width_px, height_px, where);
  require(!centerline.paths.empty(), where, ": the centerline has no path");
  require(!device.stents.empty(), where, ": the device has no stent");
  DetectionContext ctx;
  ctx.image_width_px = width_px;
  ctx.image_height_px = height_px;
  ctx.wire_diameter_mm = device.spec.wire.diameter_mm;
  {
    // Depth = third row · (X, 1) in mm: scale the matrix so that row's left part is a unit
    // vector, sign so that points in front of the source have positive depth.
    Mat34 P = camera.matrix();
    const double n = P.block<1, 3>(2, 0).norm();
    P /= n;
    if (P.block<1, 3>(2, 0).dot(camera.principal_axis()) < 0.0) P = -P;  // P·(source, 1) = 0
    ctx.projection = P;
  }

  for (std::size_t p = 0; p < centerline.paths.size(); ++p) {
    const auto& pts = centerline.paths[p].points;
    require(pts.size() >= 2, where, ": centerline path ", p, " has ", pts.size(),
            " point(s), expected >= 2");
    ProjectedPath path;
    double arc = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const carm::ImagePoint ip = camera.project(pts[i]);
      require(ip.depth_mm > 0.0, where, ": centerline path ", p, " point ", i,
              " lies behind the X-ray source (depth ", ip.depth_mm, " mm)");
      if (i > 0) arc += (pts[i] - pts[i - 1]).norm();
      path.points_px.push_back(ip.pixel);
      path.arc_mm.push_back(arc);
      path.px_per_mm.push_back(camera.px_per_mm_at_depth(ip.depth_mm).x());
      if (centerline.paths[p].radius_mm.size() == pts.size()) path.radius_mm.push_back(centerline.paths[p].radius_mm[i]);
      path.points_mm.push_back(pts[i]);
    }
    ctx.paths.push_back(std::move(path));
  }

  // Branches: main first, then the others in file order.
  const auto& branches = device.spec.branches;
  std::size_t main = 0;
  for (std::size_t b = 0; b < branches.size(); ++b)
    if (branches[b].id == "main") main = b;
  std::vector<std::size_t> order{main};
  for (std::size_t b = 0; b < branches.size(); ++b)
    if (b != main) order.push_back(b);
  const Vec3 main_start = branches[main].start_mm;
  const Vec3 main_dir = (branches[main].end_mm - main_start).normalized();
  for (std::size_t k = 0; k < order.size(); ++k) ctx.branches.push_back({branches[order[k]].id, {}});

  for (std::size_t i = 0; i < device.stents.size(); ++i) {
    const auto& st = device.stents[i];
    const auto& spec = device.spec.stents[i];
    const auto it = std::find_if(order.begin(), order.end(), [&](std::size_t b) { return branches[b].id == st.branch; });
    require(it != order.end(), where, ": stent ", i, " is on unknown branch '", st.branch, "'");
    const std::size_t k = static_cast<std::size_t>(it - order.begin());
    const auto& br = branches[*it];
    const Vec3 dir = (br.end_mm - br.start_mm).normalized();
    ExpectedStent e;
    e.branch = static_cast<int>(k);
    e.position_mm = (br.start_mm - main_start).dot(main_dir) + spec.center_mm * dir.dot(main_dir);
    e.height_mm = spec.height_mm;
    e.diameter_mm = spec.diameter_mm;
    e.wire_length_mm = st.path.length_mm();
    e.marker_positions_mm = st.markers_mm;
    for (const auto& f : st.fenestrations)
      e.marker_positions_mm.insert(e.marker_positions_mm.end(), f.markers_mm.begin(), f.markers_mm.end());
    e.markers = static_cast<int>(e.marker_positions_mm.size());
    e.wire_mm = st.path.sample(0.5);
    e.peaks = st.path.apex_count() / 2;
    e.branch_center_mm = spec.center_mm;
    ctx.stents.push_back(e);
    ctx.branches[k].stents.push_back(static_cast<int>(i));
  }
  // Proximal -> distal within each branch (device files need not list them in order).
  for (auto& b : ctx.branches)
    std::sort(b.stents.begin(), b.stents.end(), [&](int x, int y) {
      return ctx.stents[static_cast<std::size_t>(x)].position_mm < ctx.stents[static_cast<std::size_t>(y)].position_mm;
    });
  return ctx;
}

}  // namespace evar::imaging
