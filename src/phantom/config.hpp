#pragma once
// A phantom recipe: which device, which anatomy, how it is deployed, the C-arm view and the
// rendering — read from a preset JSON (data/phantom/NAME.json, format
// "evardeploy-phantom/1") optionally patched by a user's params file (RFC 7396 merge patch:
// the same keys, only those to change). Every numeric value below may be given in a file as
// a number, or as a range [lo, hi] drawn uniformly from the case seed. docs/phantom.md lists
// every key.
#include <cstdint>
#include <optional>
#include <string>

#include "io/case_spec.hpp"
#include "phantom/anatomy.hpp"
#include "phantom/background.hpp"
#include "phantom/fluoro.hpp"
#include "phantom/lumen_surface.hpp"

namespace evar::phantom {

/// How the device is placed and deployed.
struct PlacementParams {
  double proximal_offset_mm = 3.0;   ///< proximal device end below the lowest renal ostium (along the graft path)
  double device_rotation_deg = 0.0;  ///< rotation of the whole device about its axis (0: ipsilateral leg to the patient's right)
  double stent_twist_sd_deg = 4.0;   ///< per-stent random twist about its own axis (normal sd)
  double path_smoothing_mm = 25.0;   ///< Gaussian σ that straightens the graft path in the sac
  double wall_clearance_mm = 1.0;    ///< graft path kept this far inside (local radius − stent radius)
  std::string ipsilateral_side = "right";  ///< iliac of the device's ipsilateral leg
  // Fenestrated devices: the side branches are moved to the fenestrations (custom-made
  // graft), then offset by a controlled misalignment.
  double fenestration_level_mm = 8.0;          ///< mean fenestration height above the z = 0 renal level
  double fenestration_misalignment_mm = 1.0;   ///< ostium offset from its fenestration centre (random direction on the wall)
};

/// The C-arm view: C-arm parameters (FORMATS.md views[i].carm), whether the isocenter is
/// put on the device's centre, and whether the device is framed (see framing.hpp).
struct ViewParams {
  io::CarmParams carm;           ///< defaults: mobile C-arm, 2×2-binned detector (see defaults())
  bool isocenter_on_device = true;  ///< isocenter = centre of the deployed wire's bounding box
  bool random_sign = false;      ///< flip each angle's sign with probability 1/2 (LAO/RAO, CRAN/CAUD)
  /// Frame the whole device: if its projection does not fit the detector with `fit_margin`
  /// on every side, the object is moved toward the detector (source_to_isocenter_mm grows,
  /// as when the table is raised), which lowers the magnification, up to
  /// `max_source_to_isocenter_mm`.
  bool fit_device = true;
  double fit_margin = 0.06;      ///< fraction of the detector width/height kept free on each side
  double max_source_to_isocenter_mm = 820.0;  ///< ≥ 200 mm left between the device and the detector at SID 1020
};

struct PhantomConfig {
  std::string name;                 ///< the preset's name
  std::string device = "bifurcated-28-20";  ///< built-in device name (data/devices/NAME.json) or a path
  std::uint64_t seed = 1;
  bool random_anatomy = true;       ///< start from random_anatomy(seed), then apply "anatomy" keys
  AnatomyParams anatomy;            ///< after random draw and overrides
  bool centerline_side_branches = false;
  LumenMeshParams lumen;
  PlacementParams placement;
  ViewParams view;
  RenderParams render;
  BackgroundParams background;
};

/// Mobile C-arm (REFERENCES.md, Siemens Cios class): SID 1020 mm, SOD 530 mm, detector
/// 1536² at 0.194 mm binned 2×2 to 768² at 0.388 mm (4× fewer rays, same field of view).
io::CarmParams default_carm();

/// Reads a preset file, patches it with `params_file` (if not empty), sets the seed if
/// given, draws every range from the seed and validates. Errors name the file and key.
PhantomConfig load_config(const std::string& preset_file, const std::string& params_file,
                          std::optional<std::uint64_t> seed);

/// The preset file of a built-in preset name: `data_dir`/phantom/NAME.json (must exist).
std::string preset_path(const std::string& data_dir, const std::string& name);

/// The resolved configuration (every range drawn) as "evardeploy-phantom/1" JSON text; read
/// back by load_config it gives the same case.
std::string config_to_json(const PhantomConfig& config);

}  // namespace evar::phantom
