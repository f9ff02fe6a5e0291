// vouch_leg_rings (ring_checks.hpp): which legs' rings their leg's chain of fits vouches for.
// A synthetic bifurcated device: a main ring, an ipsilateral leg of 7 rings 8.5 mm apart and a
// contralateral gate of 3 rings 7.5 mm apart, fitted where the device puts them (1 mm = 2 px
// down the image), on an empty wire map unless a test draws wire.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "imaging/detection.hpp"
#include "imaging/ring_checks.hpp"
#include "imaging/ring_fit.hpp"
#include "imaging/wire_map.hpp"

namespace evar::imaging {
namespace {

constexpr double kPxPerMm = 2.0;

struct LegScene {
  DetectionContext ctx;
  std::vector<RingFit> fits;
  std::vector<std::string> status;
  std::vector<char> under_other_branch;
  WireMap map;
  DetectionParams params;
};

// Stent i's fit: centre `z_mm` down the image (x = 0 mm at u = 100 px), its model a ring of
// radius 7 mm and height 7 mm seen from the side (a 14 × 14 px box outline).
RingFit fit_at(double x_mm, double z_mm) {
  RingFit f;
  f.fitted = true;
  f.center_mm = Vec3(x_mm, 0.0, z_mm);
  f.center_px = Vec2(100.0 + kPxPerMm * x_mm, 20.0 + kPxPerMm * z_mm);
  f.axis_px = Vec2(0.0, 1.0);
  f.px_per_mm = kPxPerMm;
  f.cost = 0.05;
  f.on_own_wire = f.on_wire = f.in_view = 1.0;
  const double r = 7.0 * kPxPerMm, h = 3.5 * kPxPerMm;
  for (int k = 0; k <= 20; ++k) f.curve_px.push_back(f.center_px + Vec2(-r + 2.0 * r * k / 20.0, -h));
  for (int k = 0; k <= 20; ++k) f.curve_px.push_back(f.center_px + Vec2(r - 2.0 * r * k / 20.0, h));
  return f;
}

LegScene make_scene() {
  LegScene s;
  s.ctx.branches = {{"main", {}}, {"ipsilateral", {}}, {"contralateral", {}}};
  auto add = [&](int branch, double branch_center_mm, double height_mm, double x_mm, double z_mm) {
    ExpectedStent st;
    st.branch = branch;
    st.branch_center_mm = branch_center_mm;
    st.height_mm = height_mm;
    st.diameter_mm = 14.0;
    s.ctx.branches[static_cast<std::size_t>(branch)].stents.push_back(static_cast<int>(s.ctx.stents.size()));
    s.ctx.stents.push_back(st);
    s.fits.push_back(fit_at(x_mm, z_mm));
  };
  add(0, 5.0, 10.0, 0.0, 5.0);                                                  // stent 0
  for (int k = 0; k < 7; ++k) add(1, 4.0 + 8.5 * k, 7.0, 7.0, 94.0 + 8.5 * k);  // stents 1–7
  for (int k = 0; k < 3; ++k) add(2, 3.5 + 7.5 * k, 6.0, -7.0, 93.5 + 7.5 * k); // stents 8–10
  s.status.assign(s.fits.size(), "");
  s.under_other_branch.assign(s.fits.size(), 0);
  s.map.width = 200;
  s.map.height = 400;
  s.map.roi_width = s.map.width;
  s.map.roi_height = s.map.height;
  s.map.wire.assign(static_cast<std::size_t>(s.map.width * s.map.height), 0);
  return s;
}

std::vector<std::string> vouch(const LegScene& s) {
  return vouch_leg_rings(s.map, s.ctx, s.params, 1.5, s.fits, s.status, s.under_other_branch);
}

TEST(LegChain, FitsAtTheDevicesSpacingFromTheLegsEndAreVouchedForBeyondTheOtherLeg) {
  const LegScene s = make_scene();
  const std::vector<std::string> why = vouch(s);
  EXPECT_EQ(why[0], "") << "main-branch stents are not the legs' check's";
  // The gate's rings reach 21.5 mm along their branch: the ipsilateral rings starting before
  // 23.5 mm (slack 2 mm) lie beside them — stents 1–3 (0.5, 9, 17.5 mm) — the rest do not.
  for (int i = 1; i <= 3; ++i) EXPECT_NE(why[static_cast<std::size_t>(i)].find("beside the other legs"), std::string::npos) << i << ": " << why[static_cast<std::size_t>(i)];
  for (int i = 4; i <= 7; ++i) EXPECT_EQ(why[static_cast<std::size_t>(i)], "") << i;
  // The gate's own rings all lie beside the ipsilateral leg's.
  for (int i = 8; i <= 10; ++i) EXPECT_FALSE(why[static_cast<std::size_t>(i)].empty()) << i;
}

TEST(LegChain, AFitOnItsNeighboursWireBreaksTheChainAndTooShortAChainVouchesForNone) {
  LegScene s = make_scene();
  // Stent 5 fitted on stent 6's wire (a ring a whole spacing off): the run from the leg's end
  // is stents 7 and 6 only, fewer than leg_chain_min_rings.
  s.fits[5] = fit_at(7.0, 94.0 + 8.5 * 5);
  const std::vector<std::string> why = vouch(s);
  for (int i = 4; i <= 7; ++i) {
    EXPECT_NE(why[static_cast<std::size_t>(i)].find("holds 2 ring(s)"), std::string::npos) << i << ": " << why[static_cast<std::size_t>(i)];
    EXPECT_NE(why[static_cast<std::size_t>(i)].find("fitted 0.0 mm apart, sewn 8.5 mm"), std::string::npos) << why[static_cast<std::size_t>(i)];
  }
  // One more ring at the leg's end: a run of 3 (stents 5–7 counted from there) is enough.
  s = make_scene();
  s.fits[4] = fit_at(7.0, 94.0 + 8.5 * 4 + 3.0);  // 3 mm off: breaks the run below stent 5
  const std::vector<std::string> why2 = vouch(s);
  for (int i = 5; i <= 7; ++i) EXPECT_EQ(why2[static_cast<std::size_t>(i)], "") << i;
  EXPECT_NE(why2[4].find("not in its leg's chain"), std::string::npos) << why2[4];
}

TEST(LegChain, AnUntrustedFitEndsTheChain) {
  LegScene s = make_scene();
  s.status[6] = "its ring model does not fit the wire";
  const std::vector<std::string> why = vouch(s);
  EXPECT_EQ(why[6], s.status[6]) << "its own reason first";
  for (const int i : {4, 5, 7}) EXPECT_NE(why[static_cast<std::size_t>(i)].find("stent 6's fit is not trusted"), std::string::npos) << i << ": " << why[static_cast<std::size_t>(i)];
}

TEST(LegChain, WireBeyondTheLastFitNoModelExplainsRefusesTheLeg) {
  LegScene s = make_scene();
  // A ring's worth of wire a ring's height past the last fit (its model ends at v = 20 +
  // 2 × 145 + 7 px): the leg's fits may be a ring short of its end.
  const int v_end = static_cast<int>(20.0 + kPxPerMm * (94.0 + 8.5 * 6) + 3.5 * kPxPerMm);
  auto draw_row = [&](int v) {
    for (int u = 100; u <= 128; ++u) s.map.wire[static_cast<std::size_t>(u + s.map.width * v)] = 1;
  };
  for (int v : {v_end + 4, v_end + 8, v_end + 12}) draw_row(v);
  const std::vector<std::string> refused = vouch(s);
  for (int i = 4; i <= 7; ++i) EXPECT_NE(refused[static_cast<std::size_t>(i)].find("no ring model explains"), std::string::npos) << refused[static_cast<std::size_t>(i)];
  // The same wire within the last ring's own band: nothing unexplained beyond it.
  s = make_scene();
  for (int v : {v_end - 2, v_end - 6, v_end - 10}) draw_row(v);
  const std::vector<std::string> vouched = vouch(s);
  for (int i = 4; i <= 7; ++i) EXPECT_EQ(vouched[static_cast<std::size_t>(i)], "") << i;
}

}  // namespace
}  // namespace evar::imaging
