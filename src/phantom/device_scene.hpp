#pragma once
// The fluoroscopy scene of an unloaded device (as built, straight, not deployed): for
// rendered test views and benchmarks of the image processing, where the truth is the
// device's own geometry.
#include "core/types.hpp"
#include "device/device.hpp"
#include "phantom/fluoro.hpp"

namespace evar::phantom {

/// The device mapped to world by x ↦ offset_mm + rotation·x (rotation: det +1): every
/// stent's wire as capsules of the wire's radius (0.2 mm samples), its own and its
/// fenestrations' markers as 1 mm gold balls, its graft fabric as a shell of the stent's
/// radius 1 mm longer than the stent at each end; in a water abdomen (elliptic cylinder
/// 320 × 220 mm, axis along world z).
FluoroScene unloaded_device_scene(const device::Device& device, const Mat3& rotation, const Vec3& offset_mm);

}  // namespace evar::phantom
