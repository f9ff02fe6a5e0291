// The acceptance checks on every case the `phantom_cases` fixture generated
// (every preset × seed): the truth lies in the true lumen, its stents are where the image
// shows them, fenestrations end near their ostia, and the same seed reproduces the case
// byte for byte.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <tbb/global_control.h>

#include "carm/camera.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "phantom/config.hpp"
#include "phantom/generate.hpp"
#include "support/phantom_cases.hpp"

using namespace evar;
using namespace evar::phantom;

namespace {

/// A case folder read back, with the analytic anatomy rebuilt from its phantom.json (the
/// resolved recipe: anatomy fully given, so no deployment is needed to get the true wall).
struct LoadedCase {
  explicit LoadedCase(const test::PhantomCaseId& id)
      : spec(io::load_case(id.case_json())),
        device(io::read_device(spec.device_file)),
        truth(io::read_truth(spec.truth_file.value())),
        image(io::read_image2d(spec.views.at(0).image)),
        camera(carm::Camera::from_matrix(spec.views.at(0).projection_matrix.value(), id.case_json())),
        tree(build_vessel_tree(load_config((id.dir() / "phantom.json").string(), "", std::nullopt).anatomy)) {}
  io::CaseSpec spec;
  io::DeviceSpec device;
  io::TruthSpec truth;
  Image2D image;
  carm::Camera camera;
  VesselTree tree;
};

const LoadedCase& loaded(const test::PhantomCaseId& id) {
  static std::map<std::string, LoadedCase> cache;
  auto it = cache.find(id.name());
  if (it == cache.end()) it = cache.emplace(id.name(), LoadedCase(id)).first;
  return it->second;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

class EveryCase : public ::testing::TestWithParam<test::PhantomCaseId> {};

TEST_P(EveryCase, TruthStentsLieInsideTheLumen) {
  const LoadedCase& c = loaded(GetParam());
  ASSERT_EQ(c.truth.stents.size(), c.device.stents.size());
  const double r_wire = 0.5 * c.device.wire.diameter_mm;
  double worst_case = -1e9;
  for (const io::TruthStent& s : c.truth.stents) {
    double worst = -1e9;
    for (const Vec3& p : s.points_mm) worst = std::max(worst, c.tree.sdf(p, true));
    worst_case = std::max(worst_case, worst);
    // The acceptance: no wire point outside the lumen by more than the wire radius.
    // Measured against the analytic wall; lumen.vtp is within 0.4 mm of it (LumenSurface test).
    EXPECT_LE(worst, r_wire) << "stent " << s.index;
    // FORMATS.md: truth points at most 0.5 mm apart (closed ring).
    for (std::size_t i = 0; i < s.points_mm.size(); ++i)
      EXPECT_LE((s.points_mm[(i + 1) % s.points_mm.size()] - s.points_mm[i]).norm(), 0.5 + 1e-9);
    EXPECT_NEAR(s.axis.norm(), 1.0, 1e-9);  // written with 17 digits: unit to round-off
  }
  RecordProperty("worst_outside_um", static_cast<int>(std::lround(1000.0 * worst_case)));
}

// Whether `p` lies inside the convex hull of `points`: no half-plane through p holds them
// all, i.e. the directions from p to the points leave no angular gap of π or more.
bool inside_hull(const Vec2& p, const std::vector<Vec2>& points) {
  std::vector<double> angle;
  for (const Vec2& q : points)
    if ((q - p).norm() > 1e-9) angle.push_back(std::atan2(q.y() - p.y(), q.x() - p.x()));
  if (angle.size() < 3) return false;
  std::sort(angle.begin(), angle.end());
  double gap = angle.front() + 2.0 * M_PI - angle.back();
  for (std::size_t i = 1; i < angle.size(); ++i) gap = std::max(gap, angle[i] - angle[i - 1]);
  return gap < M_PI;
}

// The background level around pixel (u, v): the median of the 21 × 21 window about it. A
// wire is 1–3 px wide, so even where two struts meet it covers well under half the window;
// the level follows the spine, gas and body edge (which a global median would not).
float local_background(const Image2D& image, int u, int v) {
  constexpr int r = 10;
  std::vector<float> w;
  w.reserve((2 * r + 1) * (2 * r + 1));
  for (int j = std::max(0, v - r); j <= std::min(image.height - 1, v + r); ++j)
    for (int i = std::max(0, u - r); i <= std::min(image.width - 1, u + r); ++i) w.push_back(image.at(i, j));
  std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
  return w[w.size() / 2];
}

TEST_P(EveryCase, ProjectedBarycentersFallOnTheStentInTheImage) {
  const LoadedCase& c = loaded(GetParam());
  for (const io::TruthStent& s : c.truth.stents) {
    // The barycenter of a ring lies inside its projected outline, not on the wire itself
    // (the method's 2D barycenter is that of the stent's hull in the image). A ring seen
    // nearly edge-on (AP view of an upright stent) projects to a zig-zag band whose winding
    // number is 0 about every point, so "on the stent" is: inside the convex hull of the
    // wire pixels that are dark in the image, and most of the wire is dark (below the local
    // background level) — the stent is visible there, not lost in the background.
    const Vec2 b = c.camera.project(s.barycenter_mm).pixel;
    EXPECT_GE(b.x(), 0.0) << "stent " << s.index;
    EXPECT_LT(b.x(), c.image.width - 1.0) << "stent " << s.index;
    EXPECT_GE(b.y(), 0.0) << "stent " << s.index;
    EXPECT_LT(b.y(), c.image.height - 1.0) << "stent " << s.index;
    std::vector<Vec2> dark;
    int inside = 0;
    for (const Vec3& x : s.points_mm) {
      const Vec2 p = c.camera.project(x).pixel;
      const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
      if (u < 0 || v < 0 || u >= c.image.width || v >= c.image.height) continue;
      ++inside;
      if (c.image.at(u, v) < local_background(c.image, u, v)) dark.emplace_back(u, v);
    }
    EXPECT_EQ(inside, static_cast<int>(s.points_mm.size())) << "stent " << s.index << ": wire outside the image";
    EXPECT_GT(static_cast<int>(dark.size()), static_cast<int>(s.points_mm.size()) / 2) << "stent " << s.index;
    EXPECT_TRUE(inside_hull(b, dark)) << "stent " << s.index << ": barycenter (" << b.transpose()
                                      << ") px outside the hull of its dark wire pixels";
  }
}

// The legs of a bifurcated graft lie side by side below the flow divider (sewn to one
// another): no ring of one leg may pass through a ring of the other. Two point sets are
// apart if some plane separates them; the gap max over unit d of (min_B d·p − max_A d·p)
// is searched over 4000 directions (spacing ≈ 3.2°, so a ring of radius ≤ 10 mm may lose
// ≤ 10 · sin 3.2° ≈ 0.56 mm to the sampling): the gap must exceed −0.6 mm. A leg that
// cuts across the other (the fault this guards against) overlaps it by 3–5 mm.
TEST_P(EveryCase, LegsLieSideBySide) {
  const LoadedCase& c = loaded(GetParam());
  std::vector<Vec3> dirs;
  constexpr int kDirs = 4000;
  for (int i = 0; i < kDirs; ++i) {  // Fibonacci sphere
    const double z = 1.0 - (2.0 * i + 1.0) / kDirs, r = std::sqrt(1.0 - z * z), phi = i * M_PI * (3.0 - std::sqrt(5.0));
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  int pairs = 0;
  double min_gap = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < c.truth.stents.size(); ++a)
    for (std::size_t b = a + 1; b < c.truth.stents.size(); ++b) {
      const io::StentSpec &sa = c.device.stents[a], &sb = c.device.stents[b];
      if (sa.branch == "main" || sb.branch == "main" || sa.branch == sb.branch) continue;
      const io::TruthStent &ta = c.truth.stents[a], &tb = c.truth.stents[b];
      if ((ta.barycenter_mm - tb.barycenter_mm).norm() > 0.5 * (sa.diameter_mm + sb.diameter_mm) + 5.0) continue;
      ++pairs;
      double gap = -std::numeric_limits<double>::infinity();
      for (const Vec3& d : dirs) {
        double hi_a = -std::numeric_limits<double>::infinity(), lo_b = std::numeric_limits<double>::infinity();
        for (const Vec3& p : ta.points_mm) hi_a = std::max(hi_a, d.dot(p));
        for (const Vec3& p : tb.points_mm) lo_b = std::min(lo_b, d.dot(p));
        gap = std::max(gap, lo_b - hi_a);
      }
      EXPECT_GT(gap, -0.6) << "stents " << a << " (" << sa.branch << ") and " << b << " (" << sb.branch << ")";
      min_gap = std::min(min_gap, gap);
    }
  RecordProperty("leg_pairs_checked", pairs);
  if (pairs > 0) RecordProperty("min_gap_um", static_cast<int>(std::lround(1000.0 * min_gap)));
}

INSTANTIATE_TEST_SUITE_P(PhantomCases, EveryCase, ::testing::ValuesIn(test::phantom_cases()), test::PhantomCaseName());

// Every fenestrated case of the fixture (at least one preset has fenestrations).
TEST(PhantomFenestrations, EndNearTheirOstia) {
  const std::map<std::string, std::string> branch{{"RRA", "right_renal"}, {"LRA", "left_renal"}, {"SMA", "sma"}};
  int fenestrated_cases = 0;
  for (const test::PhantomCaseId& id : test::phantom_cases()) {
    const LoadedCase& c = loaded(id);
    bool fenestrated = false;
    for (const io::StentSpec& s : c.device.stents) fenestrated |= !s.fenestrations.empty();
    if (!fenestrated) continue;
    ++fenestrated_cases;
    ASSERT_FALSE(c.truth.fenestrations.empty()) << id.name();
    for (const io::FenestrationCenter& f : c.truth.fenestrations) {
      const Ostium* o = nullptr;
      for (const Ostium& x : c.tree.ostia)
        if (x.name == branch.at(f.id)) o = &x;
      ASSERT_NE(o, nullptr) << id.name() << " " << f.id;
      // The ostium was put at the undeployed, wall-apposed fenestration + the misalignment
      // (1 mm); deployment moves the fabric by the stent's radial change (≤ a few mm of
      // oversizing) — the fenestration must stay within the 3 mm clinical threshold
      // (REFERENCES.md) of its ostium.
      EXPECT_LT((f.center_mm - o->center_mm).norm(), 3.0) << id.name() << " " << f.id;
    }
  }
  EXPECT_GE(fenestrated_cases, 1);
}
// Determinism across processes and thread counts: the case generated here on ONE thread
// equals, byte for byte, the one the fixture's `evardeploy phantom` wrote for the same
// preset and seed with every core (stents deployed in parallel); case.json differs only by
// the folder its absolute paths name. One small case (tube) is generated in-process.
TEST(PhantomDeterminism, SameSeedByteIdenticalDifferentSeedDifferentAnatomy) {
  namespace fs = std::filesystem;
  const test::PhantomCaseId s1{"tube", 1}, s2{"tube", 2};
  const fs::path here = fs::temp_directory_path() / "evar_phantom_determinism" / s1.name();
  fs::remove_all(here);
  {
    const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    write_case_folder(generate_case(load_config(preset_path(EVAR_DATA_DIR, s1.preset), "", s1.seed)), here.string());
  }
  for (const char* f : {"lumen.vtp", "centerline.vtp", "device.json", "view0.png", "truth.json", "preview.png",
                        "phantom.json"})
    EXPECT_TRUE(slurp(here / f) == slurp(s1.dir() / f)) << f << " differs from " << s1.dir() / f;
  std::string case_here = slurp(here / "case.json");
  const std::string from = fs::absolute(here).string(), to = fs::absolute(s1.dir()).string();
  for (std::size_t at = case_here.find(from); at != std::string::npos; at = case_here.find(from, at + to.size()))
    case_here.replace(at, from.size(), to);
  EXPECT_EQ(case_here, slurp(s1.case_json()));
  // Another seed: another anatomy (the sac diameter is drawn from a continuous range).
  const PhantomConfig a = load_config((s1.dir() / "phantom.json").string(), "", std::nullopt);
  const PhantomConfig b = load_config((s2.dir() / "phantom.json").string(), "", std::nullopt);
  EXPECT_NE(a.anatomy.sac_max_diameter_mm, b.anatomy.sac_max_diameter_mm);
  EXPECT_NE(slurp(s1.dir() / "lumen.vtp"), slurp(s2.dir() / "lumen.vtp"));
  EXPECT_NE(slurp(s1.dir() / "view0.png"), slurp(s2.dir() / "view0.png"));
  fs::remove_all(here);
}

}  // namespace
