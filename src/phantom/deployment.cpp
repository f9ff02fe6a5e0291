#include "phantom/deployment.hpp"

#include <cmath>
#include <exception>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.hpp"
#include "core/log.hpp"
#include "device/beam_mesh.hpp"
#include "fem/beam_model.hpp"
#include "fem/deploy.hpp"

namespace evar::phantom {

namespace {

// One stent: its beam model at the true pose, crimped and released inside `lumen`.
DeployedStent deploy_one(const device::Stent& s, const StentPose& pose, const fem::WireMaterial& material,
                         const geometry::SignedDistanceDomain& lumen) {
  const WireMesh mesh = device::discretize(s.path);
  const std::vector<double> node_s = device::node_arc_lengths(s.path);
  fem::BeamModel model(mesh, pose.frame, material);
  DeployedStent d;
  d.index = s.index;
  d.rest_nodes_mm = model.state().positions_mm;
  fem::DeployOptions options;
  // Crimp only as far as needed to clear the wall before release (placement.hpp
  // crimp_diameter_mm): the released equilibrium does not depend on how far it was
  // crimped, and a gentler crimp keeps the continuation short.
  options.crimp_diameter_mm = pose.crimp_diameter_mm;
  fem::DeployResult r;
  try {
    r = fem::deploy(model, &lumen, options);
  } catch (const Error& e) {
    throw Error(cat("phantom: deploying stent ", s.index, " (branch ", s.branch, "): ", e.what()));
  }
  d.newton_iterations = r.newton_iterations();
  d.ring.nodes_mm = r.state.positions_mm;
  for (const Mat3& R : r.state.rotations) d.ring.tangents.push_back(R.col(0).normalized());
  for (const fem::NodeContact& c : r.contacts) d.nodes_in_contact += c.gap_mm <= 0.05;
  // Apex tips are nodes (device::discretize places one at every tip).
  for (int k = 0; k < s.path.apex_count(); ++k) {
    const double sk = s.path.apex_s_mm(k);
    int best = 0;
    for (std::size_t i = 1; i < node_s.size(); ++i)
      if (std::abs(node_s[i] - sk) < std::abs(node_s[static_cast<std::size_t>(best)] - sk)) best = static_cast<int>(i);
    (k % 2 == 0 ? d.proximal_tips : d.distal_tips).push_back(best);
  }
  log::debug("phantom: stent ", s.index, " deployed, ", d.newton_iterations, " Newton iterations (crimp ",
             r.crimp.newton_iterations, ", release ", r.release.newton_iterations, " in ", r.release.steps, " steps, ",
             r.release.rejected_steps, " rejected, rest ", r.rest.newton_iterations, "), ", d.nodes_in_contact,
             " nodes on the wall");
  return d;
}

}  // namespace

std::vector<DeployedStent> deploy_stents(const device::Device& device, const DevicePlacement& placement,
                                         const geometry::SignedDistanceDomain& lumen) {
  const io::WireSpec& w = device.spec.wire;
  const fem::WireMaterial material{w.diameter_mm, w.young_modulus_mpa, w.poisson_ratio};
  const std::size_t n = device.stents.size();
  std::vector<DeployedStent> out(n);
  std::vector<std::exception_ptr> failed(n);
  // The stents do not touch each other in the model (each meets only the wall), so they are
  // independent problems: solved in parallel, each by the same sequential arithmetic as
  // alone, so the result does not depend on the thread count or schedule (byte-identical
  // cases). One stent per task: their costs differ by 10× (free sac stents vs legs).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      try {
        const device::Stent& s = device.stents[i];
        out[i] = deploy_one(s, placement.stents.at(static_cast<std::size_t>(s.index)), material, lumen);
      } catch (...) {
        failed[i] = std::current_exception();
      }
    }
  }, tbb::simple_partitioner());
  // The first failing stent in device order, whichever thread met it first.
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace evar::phantom
