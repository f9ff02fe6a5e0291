// `evardeploy detect CASE.json -o DIR [--view N]`: finds every stent in one view and writes
// DIR/detections_view<N>.json and DIR/detections_view<N>.png (hulls, barycenters,
// diameters, markers, indices over the view).
#include <filesystem>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "carm/carm_geometry.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "device/device.hpp"
#include "imaging/context.hpp"
#include "imaging/debug_image.hpp"
#include "imaging/detection.hpp"
#include "imaging/detections_json.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/mesh_io.hpp"

namespace {

struct DetectOptions {
  std::string case_file;
  std::string out_dir;
  int view = 0;
};

void run(const DetectOptions& opt) {
  using namespace evar;
  const io::CaseSpec spec = io::load_case(opt.case_file);
  require(opt.view >= 0 && opt.view < static_cast<int>(spec.views.size()), opt.case_file, ": --view ", opt.view,
          " but the case has ", spec.views.size(), " view(s)");
  const io::ViewSpec& view = spec.views[static_cast<std::size_t>(opt.view)];
  const std::string where = cat(opt.case_file, ": views[", opt.view, "]");
  const carm::Camera camera = carm::from_view(view, where);

  Image2D image = io::read_image2d(view.image);
  // The detector size is known from the C-arm parameters; a bare projection matrix does
  // not give it, and then the image's own size is taken — checked against the matrix's
  // principal point and, when given, its focal length against pitch and SID.
  int width = image.width, height = image.height;
  if (view.carm) {
    width = view.carm->width_px;
    height = view.carm->height_px;
  } else {
    const std::string key = cat(where, ".projection_matrix (", view.image, ")");
    imaging::check_principal_point(camera, image.width, image.height, key);
    imaging::check_focal_length(camera, view.pixel_pitch_mm, view.source_to_detector_mm, key);
    log::info("detect: ", where, " gives no detector size (projection matrix only); using the image's ",
              image.width, " x ", image.height);
  }
  require(spec.centerline_file.has_value(), opt.case_file,
          ": detect needs the lumen centerline (key `centerline`) to separate the stents");
  const device::Device device = device::build_device(io::read_device(spec.device_file));
  const Centerline centerline = io::read_centerline(*spec.centerline_file);
  const std::optional<double> pitch =
      view.pixel_pitch_mm ? view.pixel_pitch_mm : (view.carm ? std::optional<double>(view.carm->pixel_pitch_mm)
                                                             : camera.pixel_pitch_mm());
  require(pitch.has_value(), where, ": detect needs the pixel pitch (pixel_pitch_mm or carm.pixel_pitch_mm)");
  image.spacing_mm = Vec2(*pitch, *pitch);

  const imaging::DetectionContext ctx = imaging::build_detection_context(device, centerline, camera, width, height, where);
  const auto obs = imaging::detect_stents(image, ctx);

  std::filesystem::create_directories(opt.out_dir);
  const std::string stem = opt.out_dir + "/detections_view" + std::to_string(opt.view);
  imaging::write_detections_json(stem + ".json", view.image, image.width, image.height, obs);
  imaging::write_debug_image(stem + ".png", image, ctx, obs);
  int observed = 0;
  for (const auto& o : obs) {
    observed += o.observed;
    if (!o.observed) log::info("stent ", o.stent_index, ": not observed: ", o.reason);
    else if (o.markers_expected > 0)
      log::info("stent ", o.stent_index, ": ", o.markers_px.size(), " of ", o.markers_expected, " markers found");
  }
  std::cout << observed << " of " << obs.size() << " stents observed; wrote " << stem << ".json and " << stem
            << ".png\n";
}

evar::app::CommandRegistration reg{"detect", [](CLI::App& app) {
  auto opt = std::make_shared<DetectOptions>();
  auto* cmd = app.add_subcommand("detect", "Find every stent in an intra-operative view (hulls, barycenters, "
                                           "apparent diameters, markers)");
  cmd->add_option("case", opt->case_file, "case.json")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", opt->out_dir, "Output folder")->required();
  cmd->add_option("--view", opt->view, "Index of the view in case.json (default 0)");
  cmd->callback([opt] { run(*opt); });
}};

}  // namespace
