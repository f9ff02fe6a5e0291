#include "imaging/detections_json.hpp"

#include <fstream>
#include <iomanip>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace evar::imaging {
namespace {

nlohmann::json vec(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }

nlohmann::json vecs(const std::vector<Vec2>& ps) {
  auto a = nlohmann::json::array();
  for (const Vec2& p : ps) a.push_back(vec(p));
  return a;
}

}  // namespace

const char* measures_name(Measures m) {
  switch (m) {
    case Measures::hull: return "hull";
    case Measures::model: return "ring model";
    case Measures::deformed_model: return "deformed ring model";
  }
  return "hull";
}

void write_detections_json(const std::string& path, const std::string& image, int width_px, int height_px,
                           const std::vector<StentObservation>& observations) {
  nlohmann::json j;
  j["format"] = "evardeploy-detections/1";
  j["image"] = image;
  j["width_px"] = width_px;
  j["height_px"] = height_px;
  auto stents = nlohmann::json::array();
  for (const auto& o : observations) {
    nlohmann::json s;
    s["index"] = o.stent_index;
    s["status"] = o.observed ? "observed" : "not observed";
    if (!o.observed) {
      s["reason"] = o.reason;
      // A leg's end ring not observed may still have its marker (a landmark, no measures).
      if (!o.markers_px.empty()) {
        s["markers_px"] = vecs(o.markers_px);
        s["marker_indices"] = o.marker_indices;
      }
    } else {
      s["barycenter_px"] = vec(o.barycenter_px);
      s["axis_px"] = vec(o.axis_direction_px);
      s["proximal_diameter_px"] = o.proximal_diameter_px;
      s["distal_diameter_px"] = o.distal_diameter_px;
      s["proximal_center_px"] = vec(o.proximal_center_px);
      s["distal_center_px"] = vec(o.distal_center_px);
      s["hull_px"] = vecs(o.hull_px);
      s["markers_px"] = vecs(o.markers_px);
      s["marker_indices"] = o.marker_indices;  // expected marker of each, −1 if only counted
      s["wire_pixel_count"] = o.wire_pixels_px.size();
      s["measured_by"] = measures_name(o.measured_by);
    }
    s["markers_expected"] = o.markers_expected;
    stents.push_back(std::move(s));
  }
  j["stents"] = std::move(stents);
  std::ofstream out(path);
  require(static_cast<bool>(out), "write_detections_json: cannot open '", path, "' for writing");
  out << std::setw(2) << j << '\n';
  require(static_cast<bool>(out), "write_detections_json: writing '", path, "' failed");
}

}  // namespace evar::imaging
