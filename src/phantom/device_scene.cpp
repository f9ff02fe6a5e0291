#include "phantom/device_scene.hpp"

namespace evar::phantom {

FluoroScene unloaded_device_scene(const device::Device& device, const Mat3& rotation, const Vec3& offset_mm) {
  auto world = [&](const Vec3& x) { return Vec3(offset_mm + rotation * x); };
  FluoroScene scene;
  for (const auto& st : device.stents) {
    WireObject w;
    for (const Vec3& p : device::wire_in_device(st, 0.2)) w.points_mm.push_back(world(p));
    w.radius_mm = 0.5 * device.spec.wire.diameter_mm;
    scene.wires.push_back(std::move(w));
    for (const Vec3& m : st.markers_mm) scene.markers.push_back({world(st.frame.to_world(m)), 0.5, mu::kGold});
    for (const auto& f : st.fenestrations)
      for (const Vec3& m : f.markers_mm) scene.markers.push_back({world(st.frame.to_world(m)), 0.5, mu::kGold});
    ShellObject fabric;
    fabric.center_mm = world(st.frame.origin);
    fabric.axis = rotation * st.frame.rotation.col(2);
    fabric.radius_mm = st.radius_mm;
    fabric.half_height_mm = 0.5 * st.height_mm + 1.0;
    scene.fabric.push_back(fabric);
  }
  SolidObject abdomen;
  abdomen.cylinder = true;
  abdomen.semi_axes_mm = Vec3(160.0, 110.0, 300.0);
  scene.background.push_back(abdomen);
  return scene;
}

}  // namespace evar::phantom
