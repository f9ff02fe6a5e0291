#include "phantom/placement.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/log.hpp"
#include "phantom/curve.hpp"
#include "phantom/random.hpp"

namespace evar::phantom {
namespace {

constexpr double kStep = 0.5;  // mm, graft path sampling

// Keeps a smoothed path within `allowed(i)` of the centerline point it came from.
void clamp_to(std::vector<Vec3>& path, const std::vector<Vec3>& center, const std::vector<double>& allowed) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec3 off = path[i] - center[i];
    const double n = off.norm();
    if (n > allowed[i]) path[i] = center[i] + (allowed[i] / n) * off;
  }
}

// Parallel transport of x0 (made perpendicular to the first tangent) along the path.
std::vector<Vec3> transport(const std::vector<Vec3>& p, Vec3 x) {
  std::vector<Vec3> xs(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 t = (i + 1 < p.size() ? p[i + 1] - p[i] : p[i] - p[i - 1]).normalized();
    x = (x - x.dot(t) * t).normalized();
    xs[i] = x;
  }
  return xs;
}

// Pushes points that come closer than `clearance` to the wall back inside along −∇sdf.
void keep_inside(std::vector<Vec3>& path, const VesselTree& tree, double clearance) {
  for (Vec3& p : path)
    for (int it = 0; it < 8; ++it) {
      const double f = tree.sdf(p, false);
      if (f <= -clearance) break;
      constexpr double h = 0.05;
      Vec3 g;
      for (int d = 0; d < 3; ++d) {
        Vec3 e = Vec3::Zero();
        e[d] = h;
        g[d] = (tree.sdf(p + e, false) - tree.sdf(p - e, false)) / (2 * h);
      }
      if (g.norm() < 1e-9) break;
      p -= (f + clearance) * g.normalized();
    }
}

// Point, tangent and transported x at arc length s of a path.
RigidFrame frame_at(const GraftPath& path, const std::vector<double>& arc, double s) {
  const Vec3 z = tangent_at(path.points_mm, arc, s);
  const Vec3 x0 = point_at(path.x_axis, arc, s);
  const Vec3 x = (x0 - x0.dot(z) * z).normalized();
  RigidFrame f;
  f.origin = point_at(path.points_mm, arc, s);
  f.rotation.col(0) = x;
  f.rotation.col(1) = z.cross(x);
  f.rotation.col(2) = z;
  return f;
}

double z_to_arc(const CenterlinePath& path, double z) {
  // The suprarenal aorta and the neck run down along −z from the inlet.
  double s = 0.0;
  for (std::size_t i = 1; i < path.points.size(); ++i) {
    const double za = path.points[i - 1].z(), zb = path.points[i].z();
    const double len = (path.points[i] - path.points[i - 1]).norm();
    if (za >= z && zb < z) return s + len * (za - z) / (za - zb);
    s += len;
  }
  throw Error(cat("placement: level z = ", z, " mm not found on the aortic centerline"));
}

// How far (mm, > 0 = outside) the stent's crimped cylinder — radius `r_mm` about the frame's
// z axis, height `h_mm` centred on its origin — reaches out of the lumen at its worst
// sample (24 angles × 5 levels: the crimped wire's peaks and valleys lie on the end rims).
double cylinder_excess_mm(const VesselTree& tree, const RigidFrame& f, double r_mm, double h_mm) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 5; ++k)
    for (int a = 0; a < 24; ++a) {
      const double phi = a * std::numbers::pi / 12.0;
      const Vec3 local(r_mm * std::cos(phi), r_mm * std::sin(phi), h_mm * (k / 4.0 - 0.5));
      worst = std::max(worst, tree.sdf(f.to_world(local), false));
    }
  return worst;
}

bool fenestrated(const device::Device& d) {
  for (const device::Stent& s : d.stents)
    if (!s.fenestrations.empty()) return true;
  return false;
}

}  // namespace

double crimp_diameter_mm(const device::Device& device, const device::Stent& stent, double lumen_radius_mm) {
  return std::max(device.spec.launcher_diameter_mm, std::min(stent.radius_mm, 1.4 * lumen_radius_mm));
}

DevicePlacement place_device(const device::Device& device, const VesselTree& tree, const PlacementParams& params,
                             std::uint64_t seed) {
  require(!device.stents.empty(), "placement: the device has no stents");
  Rng rng(seed, Stream::Placement);
  const Centerline cl = vessel_centerline(tree, false);
  const int ipsi = params.ipsilateral_side == "left" ? 1 : 0;
  const io::BranchSpec* main = nullptr;
  for (const io::BranchSpec& b : device.spec.branches)
    if (b.id == "main") main = &b;
  require(main != nullptr, "placement: device \"", device.spec.name, "\": expected a branch with id \"main\"");
  double r_main = 0.0;
  for (const device::Stent& s : device.stents)
    if (s.branch == "main") r_main = std::max(r_main, s.radius_mm);

  // Main path: the ipsilateral centerline pulled taut like a string inside a corridor —
  // repeated Gaussian smoothing, each time clamped to within (local radius − stent radius
  // − clearance) of the centerline — so it runs straight through the sac and stays
  // central where the lumen is narrower than the stent.
  std::vector<Vec3> center = cl.paths[ipsi].points;
  std::vector<double> radius = cl.paths[ipsi].radius_mm;
  resample(center, radius, kStep);
  std::vector<double> allowed(radius.size());
  for (std::size_t i = 0; i < radius.size(); ++i)
    allowed[i] = std::max(0.0, radius[i] - r_main - params.wall_clearance_mm);
  std::vector<Vec3> route = center;
  std::vector<double> none;
  for (int it = 0; it < 30; ++it) {
    smooth(route, none, params.path_smoothing_mm, 0.0);
    clamp_to(route, center, allowed);
  }
  smooth(route, none, 2.0, 0.0);

  // Landing: device z = 0 at this arc length of the route.
  double s_land = 0.0;
  if (fenestrated(device)) {
    double zf = 0.0;
    int n = 0;
    for (const device::Stent& s : device.stents)
      for (const device::Fenestration& f : s.fenestrations) {
        zf += s.frame.to_world(f.center_mm).z();
        ++n;
      }
    s_land = z_to_arc(cl.paths[ipsi], params.fenestration_level_mm) - zf / n;
  } else {
    double z_low = std::numeric_limits<double>::infinity();
    for (const Ostium& o : tree.ostia)
      if (o.name == "right_renal" || o.name == "left_renal") z_low = std::min(z_low, o.center_mm.z());
    require(std::isfinite(z_low), "placement: the anatomy has no renal ostia");
    s_land = z_to_arc(cl.paths[ipsi], z_low) + params.proximal_offset_mm;
  }
  require(s_land > 5.0, "placement: the device's proximal end would lie above the aortic inlet (landing at ",
          s_land, " mm along the centerline)");
  DevicePlacement out;
  const std::size_t first = static_cast<std::size_t>((s_land - 5.0) / kStep);
  out.main.points_mm.assign(route.begin() + static_cast<long>(first), route.end());
  out.main.device_z0_mm = -(s_land - first * kStep);
  // Device +x towards the ipsilateral side at rotation 0, then the device rotation.
  {
    const Vec3 t0 = (out.main.points_mm[1] - out.main.points_mm[0]).normalized();
    Vec3 x0(ipsi == 0 ? -1.0 : 1.0, 0.0, 0.0);
    x0 = (x0 - x0.dot(t0) * t0).normalized();
    x0 = axis_angle(t0, params.device_rotation_deg * std::numbers::pi / 180.0) * x0;
    out.main.x_axis = transport(out.main.points_mm, x0);
  }
  const std::vector<double> main_arc = arc_lengths(out.main.points_mm);

  // Legs: offset from the main path as in the device frame, then into their iliac.
  std::vector<std::string> leg_ids;
  std::vector<double> leg_apart_z;  // device z (of a stent's proximal end) down to which each leg lies beside the other
  std::vector<double> leg_slide, leg_side;  // mm slid distally; +1 on the device's +x side
  std::vector<RigidFrame> leg_divider;      // the main path's frame at each leg's start (flow divider)
  struct SeptumSite {
    std::size_t stent;   // index into out.stents
    double side;         // +1: the leg on the device's +x side
    Vec3 origin, x_axis; // the main path's frame at the flow divider
    double room;         // side · p ≤ room keeps the crimped stent clear of the plane u = p
  };
  std::vector<SeptumSite> septa;
  // mm: a stent starting below the bifurcation level still shares the carina's
  // fillet region (2 mm) and the iliacs' first millimetres with the other leg.
  constexpr double kBesideMargin = 15.0;
  for (const io::BranchSpec& b : device.spec.branches) {
    if (b.id == "main") continue;
    const Vec3 dir = (b.end_mm - b.start_mm).normalized();
    require(dir.z() > 0.99, "placement: device branch \"", b.id, "\": expected a leg parallel to the main branch (+z), found direction ",
            dir.transpose());
    double r_leg = 0.0;
    for (const device::Stent& s : device.stents)
      if (s.branch == b.id) r_leg = std::max(r_leg, s.radius_mm);
    const int side = b.start_mm.x() >= 0.0 ? ipsi : 1 - ipsi;
    const double z_b = b.start_mm.z();
    const Tube& iliac = tree.tubes.at(1 + side);
    const std::vector<double> il_arc = arc_lengths(iliac.points_mm);
    // The two legs of a bifurcated graft are sewn side by side below the flow divider down
    // to the aortic bifurcation (where the iliacs part; their tubes start 15 mm above it):
    // there each leg stent gets a septum (StentPose::septum), as stent–stent contact is
    // not modelled and a leg released alone expands into the other.
    const Vec3 bifurcation = point_at(iliac.points_mm, il_arc, 15.0);
    std::size_t nearest = 0;
    for (std::size_t i = 1; i < out.main.points_mm.size(); ++i)
      if ((out.main.points_mm[i] - bifurcation).squaredNorm() < (out.main.points_mm[nearest] - bifurcation).squaredNorm())
        nearest = i;
    std::vector<Vec3> pts;
    for (double z = z_b - 10.0; z <= z_b + 5.0; z += kStep) {
      const RigidFrame f = frame_at(out.main, main_arc, z - out.main.device_z0_mm);
      pts.push_back(f.origin + f.rotation.col(0) * b.start_mm.x() + f.rotation.col(1) * b.start_mm.y());
    }
    // The iliac beyond its overlap with the distal aorta (it starts 15 mm above the
    // bifurcation): from 25 mm along it.
    for (double s = 25.0; s <= il_arc.back(); s += kStep) pts.push_back(point_at(iliac.points_mm, il_arc, s));
    resample(pts, none, kStep);
    smooth(pts, none, 10.0, 0.0);
    // Clearance for the crimped leg (launcher radius + wire radius + the 0.1 mm release
    // margin below), so its stents can be released from this path (fem::deploy starts from
    // a crimp inside) — + 0.05 mm: keep_inside holds the clearance at the path's points, and
    // the cylinder between them comes closer on a bend (seed 5's bifurcated presets missed
    // the margin by 0.0007 mm over every slide).
    keep_inside(pts, tree, 0.5 * (device.spec.launcher_diameter_mm + device.spec.wire.diameter_mm) + 0.1 + 0.05);
    GraftPath leg;
    leg.points_mm = pts;
    leg.device_z0_mm = z_b - 10.0;
    leg.x_axis = transport(pts, frame_at(out.main, main_arc, z_b - 10.0 - out.main.device_z0_mm).rotation.col(0));
    // Slide the whole leg (its stents keep their spacing) distally along its path until
    // every stent's crimped cylinder (crimp radius + wire radius + margin) lies inside
    // the lumen: near the flow divider the offset leg axis can cut the carina or the
    // wall of a narrow, bending iliac, where fem::deploy cannot release it.
    const std::vector<double> leg_arc = arc_lengths(leg.points_mm);
    const double r_wire = 0.5 * device.spec.wire.diameter_mm;
    constexpr double kMargin = 0.1;  // mm: fem penalty contact activates at the wall; keep the crimped wire clear of it
    constexpr double kMaxSlide = 30.0;  // mm: beyond that the leg would no longer overlap the main body's gate
    double worst_excess = 0.0;
    int worst_stent = -1;
    bool fits = false;
    double applied_slide = 0.0;
    for (double slide = 0.0; slide <= kMaxSlide && !fits; slide += kStep) {
      fits = true;
      for (const device::Stent& s : device.stents) {
        if (s.branch != b.id) continue;
        const double s_arc = s.frame.origin.z() - (leg.device_z0_mm - slide);
        if (s_arc + 0.5 * s.height_mm > leg_arc.back()) {
          fits = false;
          break;
        }
        const RigidFrame f = frame_at(leg, leg_arc, s_arc);
        // The tightest crimp the launcher allows; the pose below crimps more gently if that fits.
        const double r_c = 0.5 * device.spec.launcher_diameter_mm + r_wire;
        const double excess = cylinder_excess_mm(tree, f, r_c, s.height_mm) + kMargin;
        if (excess > 0.0) {
          if (slide == 0.0 || excess < worst_excess) {  // the position that came closest
            worst_excess = excess;
            worst_stent = s.index;
          }
          fits = false;
          break;
        }
      }
      if (fits) {
        leg.device_z0_mm -= slide;
        applied_slide = slide;
        if (slide > 0.0) log::debug("placement: leg \"", b.id, "\" slid ", slide, " mm distally so its crimped stents fit the lumen");
      }
    }
    require(fits, "placement: device branch \"", b.id, "\": stent ", worst_stent,
            "'s crimped cylinder (launcher radius + wire radius) reaches at best ", worst_excess - kMargin,
            " mm out of the lumen (", kMargin, " mm margin required inside) over positions up to ", kMaxSlide,
            " mm distally along its iliac path; expected a lumen wide enough for the crimped leg");
    out.legs.push_back(std::move(leg));
    leg_ids.push_back(b.id);
    // A stent shares the aorta with the other leg while its proximal end is above the
    // bifurcation (device z of the stent, after the slide).
    leg_apart_z.push_back(main_arc[nearest] + out.main.device_z0_mm - applied_slide);
    leg_slide.push_back(applied_slide);
    leg_divider.push_back(frame_at(out.main, main_arc, z_b - out.main.device_z0_mm));
    leg_side.push_back(b.start_mm.x() >= 0.0 ? 1.0 : -1.0);
  }

  for (const device::Stent& s : device.stents) {
    const GraftPath* path = &out.main;
    std::optional<std::size_t> leg_k;
    for (std::size_t k = 0; k < leg_ids.size(); ++k)
      if (leg_ids[k] == s.branch) path = &out.legs[k], leg_k = k;
    const std::vector<double> arc = path == &out.main ? main_arc : arc_lengths(path->points_mm);
    const double s_arc = s.frame.origin.z() - path->device_z0_mm;
    require(s_arc - 0.5 * s.height_mm >= 0.0 && s_arc + 0.5 * s.height_mm <= arc.back(), "placement: stent ", s.index,
            " (branch ", s.branch, ") does not fit in the vessel: it needs ", s_arc + 0.5 * s.height_mm,
            " mm of graft path, the path has ", arc.back(), " mm");
    StentPose pose;
    pose.index = s.index;
    pose.frame = frame_at(*path, arc, s_arc);
    pose.twist_rad = rng.normal(0.0, params.stent_twist_sd_deg * std::numbers::pi / 180.0);
    pose.frame.rotation = axis_angle(pose.frame.rotation.col(2), pose.twist_rad) * pose.frame.rotation;
    pose.lumen_radius_mm = std::max(0.0, -tree.sdf(pose.frame.origin, false));
    pose.crimp_diameter_mm = crimp_diameter_mm(device, s, pose.lumen_radius_mm);
    if (cylinder_excess_mm(tree, pose.frame, 0.5 * (pose.crimp_diameter_mm + device.spec.wire.diameter_mm), s.height_mm) >
        -0.1)  // the 0.1 mm clearance of the leg fit above
      pose.crimp_diameter_mm = device.spec.launcher_diameter_mm;
    if (leg_k && s.frame.origin.z() - 0.5 * s.height_mm <= leg_apart_z[*leg_k] + kBesideMargin) {
      // Beside the other leg: the septum is the plane u = p of the main path's frame at the
      // flow divider (u = device x from the main path; one plane for the whole carina, as
      // the legs diverge from there), the leg kept on its side. fem::deploy releases from the crimp, which must lie inside the
      // target: `room` is how far (towards the other leg) the plane may sit while clearing the
      // crimped cylinder (+ 0.1 mm, as for the wall).
      const RigidFrame& m = leg_divider[*leg_k];
      const double side = leg_side[*leg_k];
      const Vec3 towards_leg = side * m.rotation.col(0);
      const Vec3 axis = pose.frame.rotation.col(2);
      const double r_c = 0.5 * (pose.crimp_diameter_mm + device.spec.wire.diameter_mm) + 0.1;
      const Vec3 radial = towards_leg - towards_leg.dot(axis) * axis;  // the cylinder's reach towards the septum
      double room = std::numeric_limits<double>::infinity();
      for (double end : {-0.5, 0.5})
        room = std::min(room, towards_leg.dot(pose.frame.origin + end * s.height_mm * axis - m.origin) - r_c * radial.norm());
      septa.push_back({out.stents.size(), side, m.origin, m.rotation.col(0), room});
      log::debug("placement: stent ", s.index, " beside the other leg, septum room ", room, " mm");
    }
    out.stents.push_back(pose);
  }
  // One septum position p for both legs (so that they cannot overlap): side · p ≤ room for
  // every leg stent beside the other; p = 0 (the device's own x = 0 plane) if it allows.
  double p_lo = -std::numeric_limits<double>::infinity(), p_hi = std::numeric_limits<double>::infinity();
  for (const SeptumSite& q : septa) (q.side > 0.0 ? p_hi : p_lo) = q.side > 0.0 ? std::min(p_hi, q.room) : std::max(p_lo, -q.room);
  const double p = p_lo <= p_hi ? std::clamp(0.0, p_lo, p_hi) : 0.5 * (p_lo + p_hi);
  if (p != 0.0) log::debug("placement: septum at ", p, " mm from the main path (device x) so the crimped legs clear it");
  for (const SeptumSite& q : septa) {
    // Infeasible (legs crimped side by side wider than the lumen allows): each stent's own
    // plane gives way, and the legs may overlap by the difference.
    const double p_own = q.side > 0.0 ? std::min(p, q.room) : std::max(p, -q.room);
    if (p_own != p)
      log::warn("placement: stent ", q.stent, ": septum moved ", std::abs(p_own - p),
                " mm towards the other leg to clear the crimped stent; the legs may overlap by as much");
    const Vec3 n = -q.side * q.x_axis;  // allowed: side · (u − p_own) ≥ 0
    out.stents[q.stent].septum = geometry::HalfSpace{n, -q.side * (q.x_axis.dot(q.origin) + p_own)};
  }
  return out;
}

AnatomyParams align_side_branches(const AnatomyParams& anatomy, const device::Device& device,
                                  const DevicePlacement& placement, const PlacementParams& params,
                                  std::uint64_t seed) {
  Rng rng(seed ^ 0x5eedULL, Stream::Placement);
  AnatomyParams a = anatomy;
  for (const device::Stent& s : device.stents) {
    const StentPose& pose = placement.stents.at(static_cast<std::size_t>(s.index));
    for (const device::Fenestration& f : s.fenestrations) {
      // The fenestration on the graft apposed to the wall (the stent is oversized).
      Vec3 local = f.center_mm;
      const double rho = std::hypot(local.x(), local.y());
      const double r_wall = std::min(s.radius_mm, pose.lumen_radius_mm);
      if (rho > 0.0) local.head<2>() *= r_wall / rho;
      const Vec3 c = pose.frame.to_world(local);
      const Vec3 axial = pose.frame.rotation.col(2);
      const Vec3 radial = (pose.frame.rotation * Vec3(local.x(), local.y(), 0.0)).normalized();
      const Vec3 circ = axial.cross(radial);
      const double psi = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const Vec3 target = c + params.fenestration_misalignment_mm * (std::cos(psi) * axial + std::sin(psi) * circ);
      const double azimuth = std::atan2(target.x(), -target.y()) * 180.0 / std::numbers::pi;
      if (f.id == "RRA") {
        a.right_renal_azimuth_deg = azimuth;
        a.right_renal_height_mm = target.z();
      } else if (f.id == "LRA") {
        a.left_renal_azimuth_deg = azimuth;
        a.left_renal_height_mm = target.z();
      } else if (f.id == "SMA") {
        a.sma_azimuth_deg = azimuth;
        a.sma_height_mm = target.z();
      } else {
        throw Error(cat("placement: fenestration \"", f.id, "\" of stent ", s.index,
                        ": expected one of RRA, LRA, SMA (the phantom's side branches)"));
      }
    }
  }
  validate(a, "placement: side branches aligned to the fenestrations");
  return a;
}

}  // namespace evar::phantom
