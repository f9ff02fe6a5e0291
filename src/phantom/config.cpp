#include "phantom/config.hpp"

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <variant>

#include "core/error.hpp"
#include "phantom/random.hpp"

namespace evar::phantom {
namespace {

using nlohmann::json;

// One key of a section: where its value goes. Numbers accept a number or a range [lo, hi].
struct Field {
  std::string key;
  std::variant<double*, int*, bool*, std::string*> target;
};

class SectionReader {
public:
  SectionReader(std::string file, Rng& rng) : file_(std::move(file)), rng_(rng) {}

  // Reads `section` (an object at key path `where`) into the fields; unknown keys throw.
  // One uniform number is drawn per field whether it is present or not, so that changing
  // one key does not change the draws of the others.
  void read(const json& section, const std::string& where, const std::vector<Field>& fields) {
    require(section.is_object(), file_, ": ", where, ": expected an object, found ", section.dump());
    std::set<std::string> known;
    for (const Field& f : fields) known.insert(f.key);
    for (const auto& [key, value] : section.items())
      require(known.count(key) > 0, file_, ": ", where, ".", key, ": unknown key (expected one of: ", list(fields), ")");
    for (const Field& f : fields) {
      const double u = rng_.uniform();
      if (!section.contains(f.key)) continue;
      const json& v = section.at(f.key);
      const std::string at = cat(file_, ": ", where, ".", f.key);
      std::visit([&](auto* p) { assign(p, v, u, at); }, f.target);
    }
  }

private:
  static std::string list(const std::vector<Field>& fields) {
    std::string s;
    for (const Field& f : fields) s += (s.empty() ? "" : ", ") + f.key;
    return s;
  }
  static double number(const json& v, double u, const std::string& at) {
    if (v.is_number()) return require_finite(v.get<double>(), at);
    require(v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number(), at,
            ": expected a number or a range [lo, hi], found ", v.dump());
    const double lo = require_finite(v[0].get<double>(), at + "[0]"), hi = require_finite(v[1].get<double>(), at + "[1]");
    require(lo <= hi, at, ": expected a range with lo <= hi, found ", v.dump());
    return lo + u * (hi - lo);
  }
  void assign(double* p, const json& v, double u, const std::string& at) { *p = number(v, u, at); }
  void assign(int* p, const json& v, double u, const std::string& at) {
    const double x = std::round(number(v, u, at));
    require(std::abs(x) < 1e9, at, ": expected an integer, found ", v.dump());
    *p = static_cast<int>(x);
  }
  void assign(bool* p, const json& v, double, const std::string& at) {
    require(v.is_boolean(), at, ": expected true or false, found ", v.dump());
    *p = v.get<bool>();
  }
  void assign(std::string* p, const json& v, double, const std::string& at) {
    require(v.is_string() && !v.get<std::string>().empty(), at, ": expected a non-empty string, found ", v.dump());
    *p = v.get<std::string>();
  }

  std::string file_;
  Rng& rng_;
};

std::vector<Field> anatomy_fields(AnatomyParams& a) {
  return {{"inlet_diameter_mm", &a.inlet_diameter_mm},
          {"suprarenal_length_mm", &a.suprarenal_length_mm},
          {"neck_diameter_mm", &a.neck_diameter_mm},
          {"neck_length_mm", &a.neck_length_mm},
          {"neck_angulation_deg", &a.neck_angulation_deg},
          {"neck_angulation_azimuth_deg", &a.neck_angulation_azimuth_deg},
          {"sac_max_diameter_mm", &a.sac_max_diameter_mm},
          {"sac_length_mm", &a.sac_length_mm},
          {"sac_eccentricity", &a.sac_eccentricity},
          {"sac_eccentricity_azimuth_deg", &a.sac_eccentricity_azimuth_deg},
          {"distal_aorta_diameter_mm", &a.distal_aorta_diameter_mm},
          {"distal_aorta_length_mm", &a.distal_aorta_length_mm},
          {"bifurcation_angle_deg", &a.bifurcation_angle_deg},
          {"right_iliac_diameter_mm", &a.right_iliac_diameter_mm},
          {"left_iliac_diameter_mm", &a.left_iliac_diameter_mm},
          {"iliac_length_mm", &a.iliac_length_mm},
          {"iliac_tortuosity_mm", &a.iliac_tortuosity_mm},
          {"iliac_tortuosity_phase_deg", &a.iliac_tortuosity_phase_deg},
          {"renal_diameter_mm", &a.renal_diameter_mm},
          {"renal_length_mm", &a.renal_length_mm},
          {"right_renal_azimuth_deg", &a.right_renal_azimuth_deg},
          {"left_renal_azimuth_deg", &a.left_renal_azimuth_deg},
          {"right_renal_height_mm", &a.right_renal_height_mm},
          {"left_renal_height_mm", &a.left_renal_height_mm},
          {"sma_diameter_mm", &a.sma_diameter_mm},
          {"sma_height_mm", &a.sma_height_mm},
          {"sma_azimuth_deg", &a.sma_azimuth_deg},
          {"sma_length_mm", &a.sma_length_mm}};
}

std::vector<Field> placement_fields(PlacementParams& p) {
  return {{"proximal_offset_mm", &p.proximal_offset_mm},
          {"device_rotation_deg", &p.device_rotation_deg},
          {"stent_twist_sd_deg", &p.stent_twist_sd_deg},
          {"path_smoothing_mm", &p.path_smoothing_mm},
          {"wall_clearance_mm", &p.wall_clearance_mm},
          {"ipsilateral_side", &p.ipsilateral_side},
          {"fenestration_level_mm", &p.fenestration_level_mm},
          {"fenestration_misalignment_mm", &p.fenestration_misalignment_mm}};
}

std::vector<Field> view_fields(ViewParams& v, Vec3& iso) {
  io::CarmParams& c = v.carm;
  return {{"source_to_detector_mm", &c.source_to_detector_mm},
          {"source_to_isocenter_mm", &c.source_to_isocenter_mm},
          {"pixel_pitch_mm", &c.pixel_pitch_mm},
          {"width_px", &c.width_px},
          {"height_px", &c.height_px},
          {"primary_angle_deg", &c.primary_angle_deg},
          {"secondary_angle_deg", &c.secondary_angle_deg},
          {"isocenter_x_mm", &iso.x()},
          {"isocenter_y_mm", &iso.y()},
          {"isocenter_z_mm", &iso.z()},
          {"isocenter_on_device", &v.isocenter_on_device},
          {"random_sign", &v.random_sign},
          {"fit_device", &v.fit_device},
          {"fit_margin", &v.fit_margin},
          {"max_source_to_isocenter_mm", &v.max_source_to_isocenter_mm}};
}

std::vector<Field> render_fields(RenderParams& r) {
  return {{"supersample", &r.supersample},
          {"photons_per_pixel", &r.photons_per_pixel},
          {"noise", &r.noise},
          {"focal_blur_sigma_px", &r.focal_blur_sigma_px},
          {"detector_blur_sigma_px", &r.detector_blur_sigma_px},
          {"output_mean", &r.output_mean}};
}

std::vector<Field> background_fields(BackgroundParams& b) {
  return {{"enabled", &b.enabled},
          {"body_width_mm", &b.body_width_mm},
          {"body_depth_mm", &b.body_depth_mm},
          {"spine", &b.spine},
          {"gas_pockets", &b.gas_pockets}};
}

std::vector<Field> lumen_fields(LumenMeshParams& l) {
  return {{"grid_spacing_mm", &l.grid_spacing_mm}, {"target_triangles", &l.target_triangles}};
}

json parse(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), path, ": cannot open the file");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw Error(cat(path, ": not valid JSON: ", e.what()));
  }
}

// Writes the fields of a section back as plain numbers/bools/strings.
json to_json(const std::vector<Field>& fields) {
  json j = json::object();
  for (const Field& f : fields) std::visit([&](auto* p) { j[f.key] = *p; }, f.target);
  return j;
}

}  // namespace

io::CarmParams default_carm() {
  io::CarmParams c;
  c.source_to_detector_mm = 1020.0;
  c.source_to_isocenter_mm = 530.0;
  c.pixel_pitch_mm = 0.388;
  c.width_px = 768;
  c.height_px = 768;
  return c;
}

std::string preset_path(const std::string& data_dir, const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(data_dir) / "phantom" / (name + ".json");
  if (!std::filesystem::is_regular_file(p)) {
    std::string names;
    if (std::filesystem::is_directory(p.parent_path()))
      for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
        if (e.path().extension() == ".json") names += (names.empty() ? "" : ", ") + e.path().stem().string();
    throw Error(cat("phantom: --preset ", name, ": expected one of [", names, "], found no file ", p.string()));
  }
  return p.string();
}

PhantomConfig load_config(const std::string& preset_file, const std::string& params_file,
                          std::optional<std::uint64_t> seed) {
  json root = parse(preset_file);
  std::string where = preset_file;
  if (!params_file.empty()) {
    const json patch = parse(params_file);
    require(patch.is_object(), params_file, ": expected a JSON object, found ", patch.dump());
    root.merge_patch(patch);
    where = cat(preset_file, " + ", params_file);
  }
  require(root.is_object(), where, ": expected a JSON object");
  static const std::set<std::string> top{"format", "name", "device", "seed", "random_anatomy", "anatomy",
                                         "centerline_side_branches", "lumen", "placement", "view", "render",
                                         "background"};
  for (const auto& [key, value] : root.items())
    require(top.count(key) > 0, where, ": ", key, ": unknown key");
  require(root.contains("format") && root["format"] == "evardeploy-phantom/1", where,
          ": format: expected \"evardeploy-phantom/1\", found ", root.value("format", json()).dump());

  PhantomConfig c;
  c.view.carm = default_carm();
  c.name = root.value("name", std::filesystem::path(preset_file).stem().string());
  if (root.contains("device")) {
    require(root["device"].is_string(), where, ": device: expected a device name or path, found ", root["device"].dump());
    c.device = root["device"].get<std::string>();
  }
  if (root.contains("seed")) {
    require(root["seed"].is_number_unsigned(), where, ": seed: expected a non-negative integer, found ", root["seed"].dump());
    c.seed = root["seed"].get<std::uint64_t>();
  }
  if (seed) c.seed = *seed;
  if (root.contains("random_anatomy")) {
    require(root["random_anatomy"].is_boolean(), where, ": random_anatomy: expected true or false");
    c.random_anatomy = root["random_anatomy"].get<bool>();
  }
  if (root.contains("centerline_side_branches")) {
    require(root["centerline_side_branches"].is_boolean(), where, ": centerline_side_branches: expected true or false");
    c.centerline_side_branches = root["centerline_side_branches"].get<bool>();
  }
  if (c.random_anatomy) c.anatomy = random_anatomy(c.seed);
  Rng rng(c.seed, Stream::Config);
  SectionReader reader(where, rng);
  const json empty = json::object();
  const auto section = [&](const char* key) -> const json& { return root.contains(key) ? root[key] : empty; };
  Vec3 iso = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  reader.read(section("anatomy"), "anatomy", anatomy_fields(c.anatomy));
  reader.read(section("lumen"), "lumen", lumen_fields(c.lumen));
  reader.read(section("placement"), "placement", placement_fields(c.placement));
  reader.read(section("view"), "view", view_fields(c.view, iso));
  reader.read(section("render"), "render", render_fields(c.render));
  reader.read(section("background"), "background", background_fields(c.background));
  if (c.view.random_sign) {
    if (rng.uniform() < 0.5) c.view.carm.primary_angle_deg = -c.view.carm.primary_angle_deg;
    if (rng.uniform() < 0.5) c.view.carm.secondary_angle_deg = -c.view.carm.secondary_angle_deg;
    c.view.random_sign = false;  // drawn: the resolved config keeps the signs
  }
  if (iso.allFinite()) {
    c.view.carm.isocenter_mm = iso;
    c.view.isocenter_on_device = false;
  }
  validate(c.anatomy, where + ": anatomy");
  require(c.placement.ipsilateral_side == "right" || c.placement.ipsilateral_side == "left", where,
          ": placement.ipsilateral_side: expected \"right\" or \"left\", found \"", c.placement.ipsilateral_side, "\"");
  require(c.render.supersample >= 1 && c.render.supersample <= 8, where,
          ": render.supersample: expected 1..8, found ", c.render.supersample);
  require(c.view.carm.width_px >= 16 && c.view.carm.height_px >= 16 && c.view.carm.width_px <= 4096 &&
              c.view.carm.height_px <= 4096,
          where, ": view.width_px/height_px: expected 16..4096, found ", c.view.carm.width_px, " x ",
          c.view.carm.height_px);
  require(c.view.fit_margin >= 0.0 && c.view.fit_margin < 0.4, where, ": view.fit_margin: expected 0..0.4, found ",
          c.view.fit_margin);
  require(c.view.max_source_to_isocenter_mm < c.view.carm.source_to_detector_mm, where,
          ": view.max_source_to_isocenter_mm: expected less than source_to_detector_mm (",
          c.view.carm.source_to_detector_mm, "), found ", c.view.max_source_to_isocenter_mm);
  require_positive(c.render.photons_per_pixel, where + ": render.photons_per_pixel");
  require_positive(c.lumen.grid_spacing_mm, where + ": lumen.grid_spacing_mm");
  return c;
}

std::string config_to_json(const PhantomConfig& config) {
  PhantomConfig c = config;  // the field tables point into a mutable copy
  Vec3 iso = c.view.carm.isocenter_mm;
  json j;
  j["format"] = "evardeploy-phantom/1";
  j["name"] = c.name;
  j["device"] = c.device;
  j["seed"] = c.seed;
  j["random_anatomy"] = false;
  j["centerline_side_branches"] = c.centerline_side_branches;
  j["anatomy"] = to_json(anatomy_fields(c.anatomy));
  j["lumen"] = to_json(lumen_fields(c.lumen));
  j["placement"] = to_json(placement_fields(c.placement));
  json view = to_json(view_fields(c.view, iso));
  if (c.view.isocenter_on_device) {
    view.erase("isocenter_x_mm");
    view.erase("isocenter_y_mm");
    view.erase("isocenter_z_mm");
  }
  j["view"] = view;
  j["render"] = to_json(render_fields(c.render));
  j["background"] = to_json(background_fields(c.background));
  return j.dump(2) + "\n";
}

}  // namespace evar::phantom
