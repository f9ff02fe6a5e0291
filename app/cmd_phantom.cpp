// `evardeploy phantom --preset NAME [--seed N] [--params FILE.json] -o DIR`: generates a
// synthetic case (anatomy, lumen, fem-deployed ground truth, rendered C-arm view) into DIR
// as FORMATS.md says (case.json, lumen.vtp, centerline.vtp, device.json, view0.png,
// truth.json) plus preview.png and phantom.json (the resolved recipe).
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "command.hpp"
#include "core/error.hpp"
#include "phantom/config.hpp"
#include "phantom/generate.hpp"

namespace {

struct PhantomOptions {
  std::string preset = "bifurcated-20";
  std::optional<std::uint64_t> seed;
  std::string params;
  std::string output;
};

void run(const PhantomOptions& o) {
  using namespace evar::phantom;
  const PhantomConfig config = load_config(preset_path(evar::app::data_dir(), o.preset), o.params, o.seed);
  const PhantomCase c = generate_case(config);
  write_case_folder(c, o.output);
  int touching = 0;
  for (const DeployedStent& d : c.deployed) touching += d.nodes_in_contact > 0;
  std::cout << "phantom " << config.name << " (seed " << config.seed << "): " << c.device.spec.name << ", "
            << c.deployed.size() << " stents deployed (" << touching << " touching the wall), lumen "
            << c.lumen.num_triangles() << " triangles, view " << c.carm.width_px << "x" << c.carm.height_px << " at "
            << std::fixed << std::setprecision(1) << c.carm.primary_angle_deg << " / " << c.carm.secondary_angle_deg
            << " deg -> " << o.output << "\n  times:";
  for (const auto& [step, s] : c.timings_s) std::cout << " " << step << " " << std::setprecision(2) << s << " s;";
  std::cout << " total " << c.total_s << " s\n";
}

const evar::app::CommandRegistration registration{"phantom", [](CLI::App& app) {
  auto opts = std::make_shared<PhantomOptions>();
  auto* cmd = app.add_subcommand("phantom", "Generate a synthetic AAA case with ground truth and a rendered C-arm view");
  cmd->add_option("--preset", opts->preset,
                  "Preset in data/phantom: bifurcated-20, fenestrated, tube, oblique, low-dose")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Case seed (anatomy, placement, view ranges, noise); default: the preset's");
  cmd->add_option("--params", opts->params, "JSON merge patch over the preset (same keys, see docs/phantom.md)");
  cmd->add_option("-o,--output", opts->output, "Output case folder")->required();
  cmd->callback([opts] { run(*opts); });
}};

}  // namespace
