#include "phantom/generate.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>

#include <tbb/task_group.h>

#include "carm/carm_geometry.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "device/library.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/mesh_io.hpp"
#include "phantom/background.hpp"
#include "phantom/framing.hpp"
#include "phantom/lumen_surface.hpp"
#include "phantom/tree_domain.hpp"

namespace evar::phantom {
namespace {

class Stopwatch {
public:
  explicit Stopwatch(std::vector<std::pair<std::string, double>>& log) : log_(log) {}
  void lap(const std::string& step) {
    const auto now = std::chrono::steady_clock::now();
    log_.emplace_back(step, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }

private:
  std::vector<std::pair<std::string, double>>& log_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

bool has_fenestrations(const device::Device& d) {
  for (const device::Stent& s : d.stents)
    if (!s.fenestrations.empty()) return true;
  return false;
}

constexpr double kTruthSpacing = 0.5;  // mm, FORMATS.md: points_mm at most 0.5 mm apart

}  // namespace

io::TruthSpec make_truth(const device::Device& device, const DevicePlacement& placement,
                         const std::vector<DeployedStent>& deployed) {
  io::TruthSpec t;
  for (const DeployedStent& d : deployed) {
    io::TruthStent ts;
    ts.index = d.index;
    ts.points_mm = sample_ring(d.ring, kTruthSpacing);
    ts.barycenter_mm = ring_barycenter(ts.points_mm);
    ts.axis = stent_axis(d.ring, d.proximal_tips, d.distal_tips);
    t.stents.push_back(std::move(ts));
    const device::Stent& s = device.stents.at(static_cast<std::size_t>(d.index));
    const RigidFrame& pose = placement.stents.at(static_cast<std::size_t>(d.index)).frame;
    for (const device::Fenestration& f : s.fenestrations)
      t.fenestrations.push_back(
          {d.index, f.id, carry_point(pose.to_world(f.center_mm), d.rest_nodes_mm, d.ring.nodes_mm)});
  }
  return t;
}

FluoroScene make_scene(const PhantomCase& c) {
  FluoroScene scene;
  const double r_wire = 0.5 * c.device.spec.wire.diameter_mm;
  // The wire alloy from its modulus: nitinol ~40–80 GPa, stainless steel ~190–200 GPa.
  const double wire_mu = c.device.spec.wire.young_modulus_mpa < 120000.0 ? mu::kNitinol : mu::kStainlessSteel;
  for (std::size_t i = 0; i < c.truth.stents.size(); ++i) {
    const io::TruthStent& ts = c.truth.stents[i];
    const DeployedStent& d = c.deployed[i];
    scene.wires.push_back({ts.points_mm, true, r_wire, wire_mu});
    const device::Stent& s = c.device.stents.at(static_cast<std::size_t>(ts.index));
    const RigidFrame& pose = c.placement.stents.at(static_cast<std::size_t>(ts.index)).frame;
    const auto carry = [&](const Vec3& local) { return carry_point(pose.to_world(local), d.rest_nodes_mm, d.ring.nodes_mm); };
    for (const Vec3& m : s.markers_mm) scene.markers.push_back({carry(m), 0.5, mu::kGold});
    for (const device::Fenestration& f : s.fenestrations)
      for (const Vec3& m : f.markers_mm) scene.markers.push_back({carry(m), 0.5, mu::kGold});
    // Fabric: a thin PET shell at the stent's mean radius over its axial extent.
    double r_sum = 0.0, half = 0.0;
    for (const Vec3& p : ts.points_mm) {
      const Vec3 q = p - ts.barycenter_mm;
      const double a = q.dot(ts.axis);
      r_sum += (q - a * ts.axis).norm();
      half = std::max(half, std::abs(a));
    }
    scene.fabric.push_back({ts.barycenter_mm, ts.axis, r_sum / static_cast<double>(ts.points_mm.size()), half + 0.5, 0.1,
                            mu::kPolyester});
  }
  scene.background = patient_background(c.tree, c.config.background, c.config.seed);
  return scene;
}

PhantomCase generate_case(const PhantomConfig& config) {
  PhantomCase c;
  c.config = config;
  const auto start = std::chrono::steady_clock::now();
  Stopwatch clock(c.timings_s);
  c.device = device::load_device(config.device);
  clock.lap("device");
  c.tree = build_vessel_tree(c.config.anatomy);
  c.placement = place_device(c.device, c.tree, c.config.placement, c.config.seed);
  if (has_fenestrations(c.device)) {
    // Custom-made graft: the side branches are where the fenestrations land, ± misalignment.
    c.config.anatomy = align_side_branches(c.config.anatomy, c.device, c.placement, c.config.placement, c.config.seed);
    c.tree = build_vessel_tree(c.config.anatomy);
    c.placement = place_device(c.device, c.tree, c.config.placement, c.config.seed);
  }
  clock.lap("anatomy and placement");
  // The lumen surface (for the case folder) and the deployment (against the analytic wall)
  // are independent: the surface is contoured while the stents deploy.
  double surface_s = 0.0;
  tbb::task_group surface_task;
  surface_task.run([&] {
    const auto t0 = std::chrono::steady_clock::now();
    c.lumen = lumen_surface(c.tree, c.config.lumen);
    c.centerline = vessel_centerline(c.tree, c.config.centerline_side_branches);
    surface_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  try {
    const TreeDomain true_lumen(c.tree);  // the analytic wall that lumen.vtp approximates
    c.deployed = deploy_stents(c.device, c.placement, true_lumen);
  } catch (...) {
    surface_task.wait();  // it writes into c: finish before unwinding
    throw;
  }
  surface_task.wait();
  clock.lap("deployment and lumen surface");
  c.timings_s.emplace_back("(lumen surface alone)", surface_s);
  c.truth = make_truth(c.device, c.placement, c.deployed);
  c.carm = c.config.view.carm;
  const ViewParams& view = c.config.view;
  if (view.isocenter_on_device || view.fit_device) {
    std::vector<Vec3> wire;
    for (const io::TruthStent& s : c.truth.stents) wire.insert(wire.end(), s.points_mm.begin(), s.points_mm.end());
    if (view.isocenter_on_device)
      c.carm = frame_points(c.carm, wire, view.fit_margin,
                            view.fit_device ? view.max_source_to_isocenter_mm : c.carm.source_to_isocenter_mm);
    log::info("phantom: view isocenter (", c.carm.isocenter_mm.x(), ", ", c.carm.isocenter_mm.y(), ", ",
              c.carm.isocenter_mm.z(), ") mm, source_to_isocenter ", c.carm.source_to_isocenter_mm, " mm");
    if (view.fit_device && !projected_extent(c.carm, wire, 0.0).fits)
      log::warn("phantom: the device does not fit in the view even at source_to_isocenter_mm = ",
               c.carm.source_to_isocenter_mm, "; some stents are outside the image");
  }
  const carm::Camera camera = carm::from_carm(c.carm, "phantom: view");
  c.projection = camera.matrix();
  c.scene = make_scene(c);
  c.image = render_fluoro(c.scene, camera, c.carm.width_px, c.carm.height_px, c.carm.pixel_pitch_mm, c.config.render,
                          c.config.seed);
  clock.lap("rendering");
  c.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
}

void write_case_folder(const PhantomCase& c, const std::string& out_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const fs::path dir(out_dir);
  io::write_surface((dir / "lumen.vtp").string(), c.lumen);
  io::write_centerline((dir / "centerline.vtp").string(), c.centerline);
  io::write_device((dir / "device.json").string(), c.device.spec);
  io::write_png((dir / "view0.png").string(), c.image, 16);
  io::write_png((dir / "preview.png").string(), preview_8bit(c.image), 8);
  io::write_truth((dir / "truth.json").string(), c.truth);
  {
    std::ofstream f(dir / "phantom.json");
    f << config_to_json(c.config);
    require(f.good(), (dir / "phantom.json").string(), ": cannot write");
  }
  io::CaseSpec cs;
  cs.source_file = fs::absolute(dir / "case.json").string();
  cs.lumen_surface = fs::absolute(dir / "lumen.vtp").string();
  cs.centerline_file = fs::absolute(dir / "centerline.vtp").string();
  cs.device_file = fs::absolute(dir / "device.json").string();
  cs.truth_file = fs::absolute(dir / "truth.json").string();
  io::ViewSpec v;
  v.image = fs::absolute(dir / "view0.png").string();
  v.projection_matrix = c.projection;
  v.pixel_pitch_mm = c.carm.pixel_pitch_mm;
  v.source_to_detector_mm = c.carm.source_to_detector_mm;
  cs.views.push_back(v);
  io::write_case((dir / "case.json").string(), cs);
}

}  // namespace evar::phantom
