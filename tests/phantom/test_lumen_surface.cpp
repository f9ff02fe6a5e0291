#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "core/error.hpp"
#include "phantom/anatomy.hpp"
#include "phantom/config.hpp"
#include "phantom/lumen_surface.hpp"
#include "../io/scratch_dir.hpp"  // evar::test::error_of

using namespace evar;
using namespace evar::phantom;
using evar::test::error_of;

namespace {

// Closed, outward-oriented and on the analytic wall; returns the enclosed volume (mm³).
double expect_closed_oriented_on_wall(const VesselTree& tree, const TriangleMesh& mesh, double grid_spacing_mm) {
  EXPECT_NO_THROW(mesh.validate("lumen"));
  // Closed and consistently oriented: every directed edge once, its reverse once.
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < mesh.num_triangles(); ++f)
    for (int e = 0; e < 3; ++e) ++directed[{mesh.triangles(f, e), mesh.triangles(f, (e + 1) % 3)}];
  std::size_t bad = 0;
  for (const auto& [edge, count] : directed)
    if (count != 1 || directed.count({edge.second, edge.first}) != 1) ++bad;
  EXPECT_EQ(bad, 0u);
  // Outward orientation: positive enclosed volume.
  double volume6 = 0.0;
  for (Eigen::Index f = 0; f < mesh.num_triangles(); ++f) {
    const Vec3 a = mesh.vertices.row(mesh.triangles(f, 0)), b = mesh.vertices.row(mesh.triangles(f, 1)),
               c = mesh.vertices.row(mesh.triangles(f, 2));
    volume6 += a.dot(b.cross(c));
  }
  EXPECT_GT(volume6, 0.0);
  // Vertices near the analytic wall: linear interpolation of a distance-like field along a
  // voxel edge of length h errs by at most h/2; quadric decimation keeps vertices on the
  // quadrics of their faces, adding little on a smooth wall. Sample every 7th vertex.
  double worst = 0.0;
  for (Eigen::Index i = 0; i < mesh.num_vertices(); i += 7)
    worst = std::max(worst, std::abs(tree.sdf(mesh.vertices.row(i).transpose())));
  EXPECT_LT(worst, 0.5 * grid_spacing_mm);
  return volume6 / 6.0;
}

Tube straight_tube(const std::string& name, const Vec3& from, double r_from, const Vec3& to, double r_to) {
  Tube t;
  t.name = name;
  t.points_mm = {from, to};
  t.radius_mm = {r_from, r_to};
  return t;
}

TEST(LumenSurface, WatertightOrientedAndOnTheWall) {
  const VesselTree tree = build_vessel_tree(random_anatomy(11));
  LumenMeshParams mp;
  const TriangleMesh mesh = lumen_surface(tree, mp);
  EXPECT_GE(mesh.num_triangles(), 20000);
  EXPECT_LE(mesh.num_triangles(), 60000);
  expect_closed_oriented_on_wall(tree, mesh, mp.grid_spacing_mm);
}

// A segment's sampling box pads both ends by the larger radius, so under a cone's narrow
// lowest end it reaches below the tube's own box. When another tube extends the grid
// further down, that part is inside the grid but outside the tube's local buffer: reading
// it there was out of bounds (the seed-5 oblique / low-dose crash, left iliac).
TEST(LumenSurface, ConeWhoseSegmentBoxReachesBelowItsTubeBox) {
  VesselTree tree;
  const double r0 = 3.0, r1 = 30.0, len = 40.0;  // mm: the cone's box ends 27 mm above its segment's
  tree.tubes.push_back(straight_tube("cone", Vec3(10.0, 0.0, 0.0), r0, Vec3(10.0, 0.0, len), r1));
  // Leaves the cone's side at z = 25 mm and runs down to z = −85 mm: one connected lumen
  // whose grid reaches far below the cone.
  Tube side = straight_tube("side", Vec3(10.0, 0.0, 25.0), 5.0, Vec3(-60.0, 0.0, 25.0), 5.0);
  side.points_mm.push_back(Vec3(-60.0, 0.0, -80.0));
  side.radius_mm.push_back(5.0);
  tree.tubes.push_back(side);
  LumenMeshParams mp;
  const TriangleMesh mesh = lumen_surface(tree, mp);
  expect_closed_oriented_on_wall(tree, mesh, mp.grid_spacing_mm);
  // Nothing of the cone is lost: its lowest point is its start sphere's, z = −r0 (the side
  // tube stays at x < −10 mm below z = 20 mm); within h/2 as on the wall.
  double zmin_cone = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < mesh.num_vertices(); ++i)
    if (mesh.vertices(i, 0) > -10.0) zmin_cone = std::min(zmin_cone, mesh.vertices(i, 2));
  EXPECT_NEAR(zmin_cone, -r0, 0.5 * mp.grid_spacing_mm);
  // Its widest part too: the top rim, radius r1 about x = 10 mm.
  EXPECT_NEAR(mesh.bounds().second.x(), 10.0 + r1, 0.5 * mp.grid_spacing_mm);
}

// The case that crashed: the tree of `evardeploy phantom --preset oblique --seed 5` (a
// bifurcated device: the tree does not depend on the placement).
TEST(LumenSurface, ObliqueSeed5Tree) {
  const PhantomConfig c = load_config(preset_path(EVAR_DATA_DIR, "oblique"), "", 5);
  const VesselTree tree = build_vessel_tree(c.anatomy);
  const TriangleMesh mesh = lumen_surface(tree, c.lumen);
  expect_closed_oriented_on_wall(tree, mesh, c.lumen.grid_spacing_mm);
}

TEST(LumenSurface, InvalidTreesAreRejectedWithTheirPlace) {
  const auto tree_of = [](const Tube& t) {
    VesselTree tree;
    tree.tubes = {straight_tube("aorta", Vec3(0, 0, 0), 10.0, Vec3(0, 0, 50), 10.0), t};
    return tree;
  };
  const auto message = [](const VesselTree& tree) { return error_of([&] { lumen_surface(tree); }); };
  EXPECT_NE(message(VesselTree{}).find("at least one tube, found none"), std::string::npos);

  Tube one = straight_tube("sma", Vec3(0, 0, 0), 3.0, Vec3(0, 0, 10), 3.0);
  one.points_mm.pop_back();
  one.radius_mm.pop_back();
  EXPECT_NE(message(tree_of(one)).find("tubes[1] (\"sma\"): expected at least 2 centre points, found 1"),
            std::string::npos);

  Tube radii = straight_tube("sma", Vec3(0, 0, 0), 3.0, Vec3(0, 0, 10), 3.0);
  radii.radius_mm.push_back(3.0);
  EXPECT_NE(message(tree_of(radii)).find("expected one radius per point (2), found 3"), std::string::npos);

  Tube nan = straight_tube("sma", Vec3(0, 0, 0), 3.0, Vec3(0, std::nan(""), 10), 3.0);
  EXPECT_NE(message(tree_of(nan)).find("tubes[1] (\"sma\").points_mm[1]: expected finite coordinates"),
            std::string::npos);

  Tube zero = straight_tube("sma", Vec3(0, 0, 0), 0.0, Vec3(0, 0, 10), 3.0);
  EXPECT_NE(message(tree_of(zero)).find("tubes[1] (\"sma\").radius_mm[0]: expected a finite radius > 0 mm, found 0"),
            std::string::npos);

  Tube end = straight_tube("sma", Vec3(0, 0, 0), 3.0, Vec3(0, 0, 0), 3.0);
  EXPECT_NE(message(tree_of(end)).find("capped end: expected points_mm[0] and [1] distinct"), std::string::npos);
  end.capped_end = false;  // an uncapped zero-length segment is a ball: valid
  EXPECT_NO_THROW(lumen_surface(tree_of(end)));

  VesselTree far = tree_of(straight_tube("sma", Vec3(0, 0, 0), 3.0, Vec3(1e6, 0, 0), 3.0));  // metres as mm
  EXPECT_NE(message(far).find("voxels; expected at most 2^31"), std::string::npos);
}

}  // namespace
