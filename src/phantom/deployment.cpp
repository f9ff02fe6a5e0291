#include "phantom/deployment.hpp"

#include <cmath>
#include <exception>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.hpp"
#include "core/log.hpp"
#include "device/beam_mesh.hpp"
#include "fem/beam_model.hpp"
#include "fem/deploy.hpp"
#include "geometry/convex_polyhedron.hpp"
#include "phantom/anatomy.hpp"

namespace evar::phantom {

namespace {

// The lumen on one side of a septum plane: phi = smooth max(phi_lumen, n·x − d) with
// blending width kSeptumBlend. A plain max (geometry::IntersectionDomain) has a crease
// where the plane meets the wall, on which Newton stalls (the last gate stent near the
// carina); the smooth max is C¹ and its Hessian, (1 − w) H_a + w H_b + (g_a − g_b)(g_a −
// g_b)ᵀ / (2k), is exact and positive semi-definite where H_a is.
class SeptumDomain final : public geometry::SignedDistanceDomain {
public:
  SeptumDomain(const geometry::SignedDistanceDomain& lumen, const geometry::HalfSpace& h)
      : lumen_(lumen), n_(h.normal.normalized()), d_(h.offset_mm / h.normal.norm()) {}
  double value(const Vec3& x) const override { return -smooth_min(-lumen_.value(x), d_ - n_.dot(x), kSeptumBlend); }
  geometry::DistanceSample sample(const Vec3& x) const override {
    geometry::DistanceSample a = lumen_.sample(x);
    const double b = n_.dot(x) - d_;
    const double diff = std::abs(a.phi_mm - b);
    if (diff >= kSeptumBlend) {
      if (b > a.phi_mm) return {b, n_, Mat3::Zero()};
      return a;
    }
    // smooth max(a, b) = max − k h²/4 ... sign-mirrored smooth_min: the larger gets weight 1 − w.
    const double h = (kSeptumBlend - diff) / kSeptumBlend, w = 0.5 * h;
    const bool a_larger = a.phi_mm >= b;
    const Vec3 g_large = a_larger ? a.gradient : n_, g_small = a_larger ? n_ : a.gradient;
    const Vec3 dg = a.gradient - n_;
    geometry::DistanceSample out;
    out.phi_mm = std::max(a.phi_mm, b) + h * h * kSeptumBlend * 0.25;
    out.gradient = (1.0 - w) * g_large + w * g_small;
    out.hessian = (a_larger ? 1.0 - w : w) * a.hessian + dg * dg.transpose() / (2.0 * kSeptumBlend);
    return out;
  }

private:
  static constexpr double kSeptumBlend = 1.0;  // mm: rounds the septum–wall crease by ≤ k/4 = 0.25 mm
  const geometry::SignedDistanceDomain& lumen_;
  Vec3 n_;
  double d_;
};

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
  // A leg beside the other is released into the lumen on its side of the septum.
  std::optional<SeptumDomain> septum;
  if (pose.septum) septum.emplace(lumen, *pose.septum);
  fem::DeployResult r;
  try {
    try {
      r = fem::deploy(model, septum ? static_cast<const geometry::SignedDistanceDomain*>(&*septum) : &lumen, options);
    } catch (const Error& e) {
      if (!septum) throw;
      // Where the septum meets the carina the release can stall (a ring squeezed into the
      // wedge between plane and wall): deploy against the lumen alone, from the start.
      log::warn("phantom: stent ", s.index, " (", s.branch, ") did not deploy beside the septum (", e.what(),
                "); deployed against the lumen alone");
      model = fem::BeamModel(mesh, pose.frame, material);
      r = fem::deploy(model, &lumen, options);
    }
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
