#pragma once
// Where the device goes before it is deployed: the graft paths (a straightened route
// through the sac, and each leg into its iliac) and every stent's true pose on them.
//
// Device frame → world: the device's main branch (its +z from the proximal end) is laid
// along the main graft path from the proximal landing point; the device +x axis starts
// towards the ipsilateral side, turned by device_rotation_deg about the path, and is carried
// along the path by parallel transport (a rotation-minimising frame). A leg branch, offset
// laterally in the device frame, follows the main path with that offset and then blends
// into its iliac's path.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/types.hpp"
#include "device/device.hpp"
#include "geometry/convex_polyhedron.hpp"
#include "phantom/anatomy.hpp"
#include "phantom/config.hpp"

namespace evar::phantom {

/// A graft path: points (world, mm, 0.5 mm apart) with the device-frame arc position of its
/// first point (device z, mm) and the transported device +x direction at each point.
struct GraftPath {
  std::vector<Vec3> points_mm;
  std::vector<Vec3> x_axis;     ///< unit, perpendicular to the path
  double device_z0_mm = 0.0;    ///< device z of points_mm[0]
};

struct StentPose {
  int index = 0;
  RigidFrame frame;            ///< stent local → world (origin = barycenter, z' = axis)
  double lumen_radius_mm = 0;  ///< max inscribed sphere radius of the lumen at the barycenter
  double twist_rad = 0.0;      ///< the random twist applied about z'
  double crimp_diameter_mm = 0;///< crimped before release: crimp_diameter_mm(), or the launcher's if that cylinder leaves the lumen
  /// Leg stents beside the other leg (proximal end between the flow divider and the aortic
  /// bifurcation): the septum between the two legs, a half-space (world, mm) this stent
  /// must stay in while deployed (the fabric sewn between them; no stent–stent contact).
  std::optional<geometry::HalfSpace> septum;
};

struct DevicePlacement {
  GraftPath main;
  std::vector<GraftPath> legs;   ///< one per non-main branch, in device branch order (main excluded)
  std::vector<StentPose> stents; ///< device stent order
};

/// The diameter (mm) stent `stent` is crimped to before release in a lumen of inscribed
/// radius `lumen_radius_mm` at its barycenter: half the stent's diameter, at most 70 % of
/// the lumen's diameter, never below the device's launcher diameter.
double crimp_diameter_mm(const device::Device& device, const device::Stent& stent, double lumen_radius_mm);

/// Places `device` in `tree` (proximal landing below the lowest renal ostium, or for a
/// fenestrated device with its fenestrations at `fenestration_level_mm`). Random twists
/// from `seed` (Stream::Placement). Each leg is slid distally along its path (≤ 30 mm) until
/// every one of its stents, crimped (crimp_diameter_mm + wire radius), lies inside the lumen.
/// Throws evar::Error if the device does not fit (a stent beyond the end of its path, or
/// no leg position where its crimped stents fit — the message names the stent).
DevicePlacement place_device(const device::Device& device, const VesselTree& tree, const PlacementParams& params,
                             std::uint64_t seed);

/// For a fenestrated device: the side-branch ostia moved to the fenestrations of the
/// placed (undeployed, wall-apposed) device plus a misalignment of
/// `fenestration_misalignment_mm` in a random direction on the wall. Fenestration ids map
/// to branches: RRA → right renal, LRA → left renal, SMA → sma (others: evar::Error).
/// Returns the changed anatomy (azimuths and heights of those branches).
AnatomyParams align_side_branches(const AnatomyParams& anatomy, const device::Device& device,
                                  const DevicePlacement& placement, const PlacementParams& params,
                                  std::uint64_t seed);

}  // namespace evar::phantom
