#pragma once
// Ground-truth deployment with our own mechanics: every stent's beam model (device
// discretisation) at its true pose is crimped to the launcher diameter and released inside
// the true lumen (fem::deploy: crimp → release → rest, penalty contact against the lumen's
// signed-distance domain). Stents in the sac may end free, touching nothing.
#include <vector>

#include "device/device.hpp"
#include "geometry/signed_distance.hpp"
#include "phantom/placement.hpp"
#include "phantom/truth.hpp"

namespace evar::phantom {

struct DeployedStent {
  int index = 0;
  WireRing ring;                   ///< deployed nodes (world, mm) and tangents
  std::vector<Vec3> rest_nodes_mm; ///< the same nodes before crimping (at the true pose)
  std::vector<int> proximal_tips;  ///< node indices of the proximal apex tips
  std::vector<int> distal_tips;
  int newton_iterations = 0;
  int nodes_in_contact = 0;        ///< nodes whose wire surface touches the wall (gap ≤ 0.05 mm)
};

/// Deploys every stent (in device order) inside `lumen` (the true lumen: a TreeDomain),
/// in parallel (TBB; `lumen` is queried concurrently through its const interface). The
/// result does not depend on the thread count. Throws fem::ConvergenceError (an
/// evar::Error) naming the first failing stent (device order) if a stage does not converge:
/// no partial truth.
std::vector<DeployedStent> deploy_stents(const device::Device& device, const DevicePlacement& placement,
                                         const geometry::SignedDistanceDomain& lumen);

}  // namespace evar::phantom
