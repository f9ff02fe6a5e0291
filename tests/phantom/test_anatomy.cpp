#include <gtest/gtest.h>

#include <map>

#include "core/error.hpp"
#include "phantom/anatomy.hpp"

using namespace evar;
using namespace evar::phantom;

namespace {

// The smallest sampled tube segment is 0.75 mm and the build step 0.5 mm; the analytic
// wall is exact for the capsule chain, so on-wall checks allow one build step.
constexpr double kBuildStep = 0.5;

TEST(Anatomy, SameSeedSameParamsDifferentSeedDifferent) {
  const AnatomyParams a = random_anatomy(7), b = random_anatomy(7), c = random_anatomy(8);
  EXPECT_EQ(a.sac_max_diameter_mm, b.sac_max_diameter_mm);
  EXPECT_EQ(a.neck_angulation_deg, b.neck_angulation_deg);
  EXPECT_NE(a.sac_max_diameter_mm, c.sac_max_diameter_mm);
  EXPECT_LE(a.sac_max_diameter_mm, 60.0);
  EXPECT_NO_THROW(validate(a, "seed 7"));
}

TEST(Anatomy, ValidateNamesTheField) {
  AnatomyParams p;
  p.sac_max_diameter_mm = 10.0;  // narrower than the neck
  try {
    validate(p, "preset.json: anatomy");
    FAIL() << "expected evar::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sac_max_diameter_mm"), std::string::npos) << e.what();
  }
}

TEST(Anatomy, CenterlineRadiusIsTheLocalTubeRadius) {
  AnatomyParams p;
  p.sac_eccentricity = 0.0;
  p.neck_angulation_deg = 0.0;
  const VesselTree tree = build_vessel_tree(p);
  const Centerline cl = vessel_centerline(tree);
  ASSERT_EQ(cl.paths.size(), 2u);
  for (const CenterlinePath& path : cl.paths) {
    // Inlet: the suprarenal aorta, away from any branch.
    EXPECT_NEAR(path.radius_mm.front(), 0.5 * p.inlet_diameter_mm, kBuildStep);
    for (std::size_t i = 1; i < path.points.size(); ++i) EXPECT_LE((path.points[i] - path.points[i - 1]).norm(), 1.0 + 1e-9);
    double rmax = 0.0;
    for (double r : path.radius_mm) rmax = std::max(rmax, r);
    // The largest inscribed sphere is in the sac: its maximum radius (the 8 mm Gaussian
    // smoothing of the axis does not change radii; radius smoothing σ = 3 mm over a sin²
    // bump 80 mm long lowers the peak by < 0.1 mm).
    EXPECT_NEAR(rmax, 0.5 * p.sac_max_diameter_mm, 0.3);
  }
  // Outlets are far apart laterally: right iliac to −x, left to +x.
  EXPECT_LT(cl.paths[0].points.back().x(), -10.0);
  EXPECT_GT(cl.paths[1].points.back().x(), 10.0);
  EXPECT_EQ(vessel_centerline(tree, true).paths.size(), 5u);
}

TEST(Anatomy, OstiaLieOnTheAorticWall) {
  const VesselTree tree = build_vessel_tree(random_anatomy(3));
  ASSERT_EQ(tree.ostia.size(), 3u);
  for (const Ostium& o : tree.ostia) {
    EXPECT_NEAR(tube_sdf(tree.tubes[0], o.center_mm, false), 0.0, kBuildStep) << o.name;
    EXPECT_NEAR(o.direction.norm(), 1.0, 1e-9);
  }
  // Renal ostia on the patient's right (−x) and left (+x), SMA anterior (−y).
  std::map<std::string, Vec3> at;
  for (const Ostium& o : tree.ostia) at[o.name] = o.center_mm;
  EXPECT_LT(at["right_renal"].x(), -5.0);
  EXPECT_GT(at["left_renal"].x(), 5.0);
  EXPECT_LT(at["sma"].y(), -5.0);
}

}  // namespace
