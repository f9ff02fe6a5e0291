#pragma once
// One complete synthetic case, end to end: anatomy → lumen surface and centerlines →
// device placement → fem deployment inside the lumen (the truth) → rendered C-arm view,
// and the case folder of FORMATS.md.
#include <string>
#include <utility>
#include <vector>

#include "carm/camera.hpp"
#include "core/image.hpp"
#include "core/mesh.hpp"
#include "device/device.hpp"
#include "io/truth_spec.hpp"
#include "phantom/anatomy.hpp"
#include "phantom/config.hpp"
#include "phantom/deployment.hpp"
#include "phantom/fluoro.hpp"
#include "phantom/placement.hpp"

namespace evar::phantom {

struct PhantomCase {
  PhantomConfig config;           ///< resolved (ranges drawn, side branches aligned)
  device::Device device;
  VesselTree tree;
  TriangleMesh lumen;
  Centerline centerline;
  DevicePlacement placement;
  std::vector<DeployedStent> deployed;
  io::TruthSpec truth;
  FluoroScene scene;
  io::CarmParams carm;            ///< the view's C-arm (isocenter resolved)
  Mat34 projection = Mat34::Zero();
  Image2D image;                  ///< 16-bit detector image
  /// Per step, wall time (s); steps in parentheses overlap others (run concurrently).
  std::vector<std::pair<std::string, double>> timings_s;
  double total_s = 0.0;           ///< wall time of generate_case (s)
};

/// Generates the case (nothing is written). The device is a built-in name or a device.json
/// path (device::load_device). Throws evar::Error for bad parameters, a device that does
/// not fit, or a deployment that does not converge.
PhantomCase generate_case(const PhantomConfig& config);

/// The truth record from deployed stents (points ≤ 0.5 mm apart, barycenter, axis,
/// fenestration centres carried by the deformation).
io::TruthSpec make_truth(const device::Device& device, const DevicePlacement& placement,
                         const std::vector<DeployedStent>& deployed);

/// The X-ray scene of a deployed device: wires, gold markers, graft fabric per stent, and
/// the patient background.
FluoroScene make_scene(const PhantomCase& c);

/// Writes the case folder: case.json, lumen.vtp, centerline.vtp, device.json, view0.png
/// (16-bit), truth.json, preview.png (8-bit contrast-stretched) and phantom.json (the
/// resolved recipe). Creates `out_dir` if needed.
void write_case_folder(const PhantomCase& c, const std::string& out_dir);

}  // namespace evar::phantom
