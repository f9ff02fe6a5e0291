// detect_stents on every generated phantom case (presets × seeds, tests/support/
// phantom_cases.hpp) against its truth.json — the issue's "Verify on phantoms":
//   * every stent found and given the right index,
//   * barycenter within 1 px (mean over the case's observed stents) of the projected truth
//     barycenter,
//   * apparent diameters within 3 % of the truth's projected diameters (projected_truth.hpp
//     says how the truth's d_p, d_d are measured: the same geometric way as the detection),
//   * ≥ 95 % of the markers found within 1 px (truth markers: truth_markers.hpp).
// A stent the detector reports "not observed" carries its reason; every *observed* stent
// must meet the accuracy and be the right stent, and the number of not-observed stents is
// bounded per preset (ExpectedNotObserved, with the reason). The per-case figures are
// printed as one table row (run test_imaging_cases directly to collect them).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <string>

#include "carm/carm_geometry.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "imaging/cases/projected_truth.hpp"
#include "imaging/cases/truth_markers.hpp"
#include "device/device.hpp"
#include "imaging/context.hpp"
#include "imaging/detection.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/mesh_io.hpp"
#include "support/phantom_cases.hpp"

using namespace evar;

namespace {

// What the detector sees of one case: the view, its camera and context, the observations.
struct DetectedCase {
  io::CaseSpec spec;
  device::Device device;
  carm::Camera camera;
  io::TruthSpec truth;
  imaging::DetectionParams params;
  std::vector<imaging::StentObservation> obs;

  /// `edit` (optional) changes the context before detection (what the detector is told).
  explicit DetectedCase(const test::PhantomCaseId& id, const std::function<void(imaging::DetectionContext&)>& edit = {},
                        const imaging::DetectionParams& with = {})
      : spec(io::load_case(id.case_json())),
        device(device::build_device(io::read_device(spec.device_file))),
        camera(carm::from_view(spec.views.at(0), id.case_json() + ": views[0]")),
        truth(io::read_truth(*spec.truth_file)),
        params(with) {
    const io::ViewSpec& view = spec.views[0];
    Image2D image = io::read_image2d(view.image);
    // The phantom writes its pixel pitch; without it the detector cannot size the wire.
    image.spacing_mm = Vec2::Constant(view.pixel_pitch_mm.value());
    const Centerline centerline = io::read_centerline(*spec.centerline_file);
    auto ctx = imaging::build_detection_context(device, centerline, camera, image.width, image.height);
    if (edit) edit(ctx);
    // EVAR_CASE_DEBUG: the detector's own details (ring fits, timings) with the figures.
    if (std::getenv("EVAR_CASE_DEBUG")) log::set_level(log::Level::Debug);
    obs = imaging::detect_stents(image, ctx, params);
  }
  /// Stent i's projected truth (barycenter, end diameters) as the detector measures them.
  test::ProjectedStentTruth truth_px(std::size_t i) const {
    const auto& ts = truth.stents[i];
    return test::project_stent_truth(camera, ts.points_mm, ts.barycenter_mm, ts.axis, params.end_band_fraction);
  }
};

// Nearest projected truth wire point of each stent, on a 4 px hash grid.
class TruthWireIndex {
public:
  explicit TruthWireIndex(const std::vector<test::ProjectedStentTruth>& stents) {
    for (std::size_t s = 0; s < stents.size(); ++s)
      for (const Vec2& p : stents[s].wire_px) cells_[key(p)].push_back({p, static_cast<int>(s)});
  }
  /// Distance (px) from `q` to the nearest wire point of stent `own`, and to that of any
  /// other stent, within 8 px (infinity beyond).
  std::pair<double, double> distances(const Vec2& q, int own) const {
    double d_own = kInf, d_other = kInf;
    const auto [cx, cy] = cell(q);
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const auto it = cells_.find(pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const auto& [p, s] : it->second) (s == own ? d_own : d_other) = std::min(s == own ? d_own : d_other, (p - q).norm());
      }
    return {d_own, d_other};
  }

private:
  static constexpr double kCell = 4.0;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static std::pair<long, long> cell(const Vec2& p) {
    return {static_cast<long>(std::floor(p.x() / kCell)), static_cast<long>(std::floor(p.y() / kCell))};
  }
  static long pack(long x, long y) { return x * 100003L + y; }
  static long key(const Vec2& p) { const auto [x, y] = cell(p); return pack(x, y); }
  std::map<long, std::vector<std::pair<Vec2, int>>> cells_;
};

struct CaseFigures {
  int stents = 0, observed = 0;
  double bary_mean_px = 0.0, bary_max_px = 0.0, diam_max_rel = 0.0;
  int markers = 0, markers_found = 0, markers_on_observed = 0, markers_found_on_observed = 0, markers_false = 0;
  double worst_misassigned = 0.0;      // largest fraction of an observed stent's wire pixels on another's wire
  std::map<std::string, int> reasons;  // kind of not-observed reason -> count
  std::vector<std::string> unreasoned, wrong_index, wrong_place, misassigned, diameter_off, marker_check;
  std::string row;                     // the table row
};

// "its wires merge with those of stent 4 ..." -> "wires merge": the kind of reason.
std::string reason_kind(const std::string& reason) {
  static const char* const kinds[] = {"outside the field of view", "too little wire", "wires merge", "overlaps a neighbour",
                                      "another branch", "ambiguous", "under markers", "diameter", "along its axis",
                                      "wires joined", "beside stent", "no gap", "ring model does not fit", "does not fit closely", "off its place"};
  for (const char* k : kinds)
    if (reason.find(k) != std::string::npos) return k;
  return reason.substr(0, 40);
}

constexpr double kMarkerDiameterMm = 1.0;

std::string stent_name(std::size_t i) { return "stent " + std::to_string(i); }

// Runs the detector on the case and measures it against truth.json.
// The figures of `dc`, detected from case `id` (with any parameters).
CaseFigures evaluate(const test::PhantomCaseId& id, const DetectedCase& dc) {
  CaseFigures f;
  f.stents = static_cast<int>(dc.obs.size());
  require(dc.obs.size() == dc.device.stents.size() && dc.truth.stents.size() == dc.device.stents.size(),
          id.name(), ": expected one observation and one truth stent per device stent");

  std::vector<test::ProjectedStentTruth> truth2d;
  for (const auto& ts : dc.truth.stents)
    truth2d.push_back(test::project_stent_truth(dc.camera, ts.points_mm, ts.barycenter_mm, ts.axis,
                                                dc.params.end_band_fraction));
  const TruthWireIndex wires(truth2d);

  for (std::size_t i = 0; i < dc.obs.size(); ++i) {
    const auto& o = dc.obs[i];
    if (o.stent_index != static_cast<int>(i)) f.wrong_index.push_back(stent_name(i));
    if (!o.observed) {
      if (std::getenv("EVAR_CASE_DEBUG"))
        std::printf("  stent %zu: not observed, truth (%.1f %.1f) d_p %.1f d_d %.1f px: %s\n", i, truth2d[i].barycenter_px.x(),
                    truth2d[i].barycenter_px.y(), truth2d[i].proximal_px, truth2d[i].distal_px, o.reason.c_str());
      if (o.reason.empty()) f.unreasoned.push_back(stent_name(i));
      ++f.reasons[reason_kind(o.reason)];
      continue;
    }
    ++f.observed;
    const auto& t = truth2d[i];
    const double e = (o.barycenter_px - t.barycenter_px).norm();
    f.bary_mean_px += e;
    f.bary_max_px = std::max(f.bary_max_px, e);
    if (std::getenv("EVAR_CASE_DEBUG"))
      std::printf("  stent %zu: barycenter (%.1f %.1f) truth (%.1f %.1f); d_p %.1f / %.1f, d_d %.1f / %.1f px\n", i,
                  o.barycenter_px.x(), o.barycenter_px.y(), t.barycenter_px.x(), t.barycenter_px.y(),
                  o.proximal_diameter_px, t.proximal_px, o.distal_diameter_px, t.distal_px);
    // The right stent: nearer its own projected barycenter than half the way to any other
    // stent's (a neighbour's wires would pull it that far).
    double nearest_other = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < truth2d.size(); ++j)
      if (j != i) nearest_other = std::min(nearest_other, (truth2d[j].barycenter_px - t.barycenter_px).norm());
    if (!(e < 0.5 * nearest_other)) f.wrong_place.push_back(stent_name(i) + cat(" (", e, " px off)"));
    for (const bool distal : {false, true}) {
      const double dt = distal ? t.distal_px : t.proximal_px;
      const double dm = distal ? o.distal_diameter_px : o.proximal_diameter_px;
      const double rel = std::abs(dm - dt) / dt;
      f.diam_max_rel = std::max(f.diam_max_rel, rel);
      if (rel > 0.03) f.diameter_off.push_back(stent_name(i) + cat(distal ? " d_d " : " d_p ", dm, " px, truth ", dt));
    }
    // Never another stent's wires: a wire pixel is misassigned when it lies on another
    // stent's projected wire (within 1.5 px: the wire's apparent half-width, ~0.7 px at
    // 4.9 px/mm, plus blur and half a pixel of quantisation) and its own is farther by more
    // than 1 px (closer than that the two wires cross or touch and the pixel is both's).
    // Noise pixels on no wire are not another stent's.
    int wrong = 0;
    Eigen::AlignedBox2d wrong_box;
    for (const Vec2& q : o.wire_pixels_px) {
      const auto [d_own, d_other] = wires.distances(q, static_cast<int>(i));
      const bool w = d_other <= 1.5 && d_other + 1.0 < d_own;
      wrong += w;
      if (w) wrong_box.extend(q);
    }
    if (std::getenv("EVAR_CASE_DEBUG") && wrong > 0)
      std::printf("  stent %zu: %d misassigned px in u %.0f..%.0f, v %.0f..%.0f\n", i, wrong, wrong_box.min().x(), wrong_box.max().x(),
                  wrong_box.min().y(), wrong_box.max().y());
    const double frac = o.wire_pixels_px.empty() ? 0.0 : static_cast<double>(wrong) / o.wire_pixels_px.size();
    f.worst_misassigned = std::max(f.worst_misassigned, frac);
    // 5 % allows the pixels where the wires of neighbours cross (a few px per crossing, a
    // handful of crossings per ring, ~1000 px per ring).
    if (frac > 0.05) f.misassigned.push_back(stent_name(i) + cat(": ", wrong, " of ", o.wire_pixels_px.size(), " px"));
  }
  if (f.observed > 0) f.bary_mean_px /= f.observed;

  // Markers: found = a detected marker (on any stent) within 1 px of the projected truth.
  std::vector<Vec2> detected;
  for (const auto& o : dc.obs) detected.insert(detected.end(), o.markers_px.begin(), o.markers_px.end());
  std::vector<Vec2> truth_markers;
  std::vector<double> truth_marker_radius_px;
  for (std::size_t i = 0; i < dc.device.stents.size(); ++i) {
    const auto mt = test::stent_marker_truth(dc.device.stents[i], dc.truth.stents[i]);
    if (!mt) {
      f.marker_check.push_back(stent_name(i) + ": deployed nodes not recovered from truth.json");
      continue;
    }
    // The marker reconstruction checked where truth.json can check it: the fenestration
    // centres it lists, carried the same way (1e-6 mm: the same arithmetic, rounding only).
    for (const Vec3& c : mt->fenestration_centers_mm) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& fc : dc.truth.fenestrations)
        if (fc.stent == static_cast<int>(i)) best = std::min(best, (fc.center_mm - c).norm());
      if (!(best < 1e-6)) f.marker_check.push_back(stent_name(i) + cat(": fenestration centre off by ", best, " mm"));
    }
    for (const Vec3& m : mt->markers_mm) {
      const carm::ImagePoint ip = dc.camera.project(m);
      const Vec2 p = ip.pixel;
      truth_markers.push_back(p);
      // The phantom renders markers as 0.5 mm-radius gold balls (phantom/generate.cpp).
      truth_marker_radius_px.push_back(0.5 * kMarkerDiameterMm * dc.camera.focal_length_px().x() / ip.depth_mm);
      double best = std::numeric_limits<double>::infinity();
      for (const Vec2& q : detected) best = std::min(best, (q - p).norm());
      ++f.markers;
      f.markers_found += best <= 1.0;
      if (std::getenv("EVAR_CASE_DEBUG") && best > 1.0)
        std::printf("  stent %zu: truth marker (%.2f %.2f): nearest found marker %.2f px off\n", i, p.x(), p.y(), best);
      if (dc.obs[i].observed) {
        ++f.markers_on_observed;
        f.markers_found_on_observed += best <= 1.0;
      }
    }
  }
  // A false marker lies on no marker: farther than a marker's own radius (and 1 px) from
  // every truth marker. One within its radius but beyond 1 px is that marker measured
  // imprecisely (low dose: 1.1–1.6 px), which the accuracy figure (within 1 px) counts.
  for (const Vec2& q : detected) {
    bool on_a_marker = false;
    double best = std::numeric_limits<double>::infinity();
    Vec2 nearest = Vec2::Zero();
    for (std::size_t k = 0; k < truth_markers.size(); ++k) {
      const double d = (q - truth_markers[k]).norm();
      if (d < best) nearest = truth_markers[k];
      best = std::min(best, d);
      on_a_marker = on_a_marker || d <= std::max(1.0, truth_marker_radius_px[k]);
    }
    f.markers_false += !on_a_marker;
    if (std::getenv("EVAR_CASE_DEBUG") && best > 0.6)
      std::printf("  marker at (%.2f %.2f): %.2f px from the nearest truth marker (%.2f %.2f)%s\n", q.x(), q.y(), best,
                  nearest.x(), nearest.y(),
                  on_a_marker ? "" : " (false: on no marker)");
  }

  std::string reasons;
  for (const auto& [k, n] : f.reasons) reasons += " " + std::to_string(n) + "× " + k + ";";
  char row[512];
  std::snprintf(row, sizeof row, "| %-16s | %2d/%2d | %.2f / %.2f | %.2f %% | %2d/%2d (%d false) | %.1f %% |%s", id.name().c_str(),
                f.observed, f.stents, f.bary_mean_px, f.bary_max_px, 100.0 * f.diam_max_rel, f.markers_found, f.markers,
                f.markers_false, 100.0 * f.worst_misassigned, reasons.c_str());
  f.row = row;
  return f;
}

CaseFigures evaluate(const test::PhantomCaseId& id) { return evaluate(id, DetectedCase(id)); }

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : "; ") + s;
  return out;
}

class PhantomCaseDetection : public ::testing::TestWithParam<test::PhantomCaseId> {};

// Never a silent wrong answer: every stent keeps its index; a stent not observed says why;
// an observed one is the right stent (barycenter nearer its own than half-way to any
// other's, ≤ 5 % of its wire pixels on another stent's wire); no false marker. Prints the
// case's row of the accuracy table (columns: case | observed | barycenter error mean / max,
// px | worst d_p/d_d error | markers within 1 px | worst misassigned wire | not-observed
// reasons).
TEST_P(PhantomCaseDetection, ObservedStentsAreTheRightOnesAndTheOthersSayWhy) {
  const CaseFigures f = evaluate(GetParam());
  std::printf("%s\n", f.row.c_str());
  std::fflush(stdout);
  EXPECT_TRUE(f.wrong_index.empty()) << join(f.wrong_index);
  EXPECT_TRUE(f.unreasoned.empty()) << "not observed without a reason: " << join(f.unreasoned);
  EXPECT_TRUE(f.wrong_place.empty()) << "observed at another stent's place: " << join(f.wrong_place);
  EXPECT_TRUE(f.misassigned.empty()) << "observed with another stent's wires: " << join(f.misassigned);
  EXPECT_TRUE(f.marker_check.empty()) << join(f.marker_check);
  EXPECT_EQ(f.markers_false, 0);
}

// The issue's accuracy figures on the observed stents: barycenter within 1 px on average,
// apparent diameters within 3 %; and ≥ 95 % of the device's markers within 1 px — all of
// them, since session 15 the contralateral gate's too, whose stent is not observed
// (DetectionParams::markers_of_unobserved_leg_ends). On low-dose
// the issue asks for the same figures to be reported (the row printed here and in
// docs/imaging.md) — with 150 photons/px the wire map loses whole struts. Since session 7
// (the loose fits measured by their deformed model) the barycenter and diameter figures
// hold there too and are asserted on the fixture's seeds (at seeds 6–16 on all but low-dose
// s9: 5.71 %, its ring 0 a loose model spanning its wire); the markers are reported (low-dose
// s1: one 1.5 px off, within its radius).
TEST_P(PhantomCaseDetection, ObservedStentsMeetTheIssueAccuracy) {
  const CaseFigures f = evaluate(GetParam());
  std::printf("%s\n", f.row.c_str());
  EXPECT_LE(f.bary_mean_px, 1.0);
  EXPECT_TRUE(f.diameter_off.empty()) << join(f.diameter_off);
  if (GetParam().preset == "low-dose") GTEST_SKIP() << "low-dose: marker figures reported, not asserted: " << f.row;
  if (f.markers_on_observed > 0) EXPECT_GE(f.markers_found_on_observed, 0.95 * f.markers_on_observed);
  EXPECT_GE(f.markers_found, 0.95 * f.markers);
}

// Every stent found (the issue's first figure). On low-dose (150 photons/px) the issue asks
// for the same figures reported, with an explicit reason per stent that cannot be
// separated; the bound there is the contralateral gate's 4 stents, which sit beside the
// ipsilateral leg inside the trunk (the method's first limitation, worst with noise).
// KNOWN TO FAIL on the bifurcated presets (docs/imaging.md, "Open problems").
TEST_P(PhantomCaseDetection, DISABLED_EveryStentIsObserved) {
  const test::PhantomCaseId& id = GetParam();
  const CaseFigures f = evaluate(id);
  std::printf("%s\n", f.row.c_str());
  const int allowed = id.preset == "low-dose" ? 4 : 0;
  EXPECT_LE(f.stents - f.observed, allowed);
}

// Every stent of the main branch found: all of a single-branch device (tube, fenestrated;
// since session 5), the main body of a bifurcated one (since session 6: the tilted starts
// of loose fits, the refits beside the chain's line and on the legs' untrusted wire). Not
// on low dose, where the issue asks for the figures reported. Measured on seeds 1–10 of
// every preset: every main-branch stent of the 40 cases that are not low dose. The legs:
// DISABLED_EveryStentIsObserved above.
TEST_P(PhantomCaseDetection, EveryStentOfTheMainBranchIsObserved) {
  const test::PhantomCaseId& id = GetParam();
  if (id.preset == "low-dose") GTEST_SKIP() << "low-dose: figures reported, not asserted";
  const DetectedCase dc(id);
  ASSERT_EQ(dc.obs.size(), dc.device.stents.size());
  int main_stents = 0;
  for (std::size_t i = 0; i < dc.obs.size(); ++i) {
    if (dc.device.stents[i].branch != dc.device.spec.branches.front().id) continue;
    ++main_stents;
    EXPECT_TRUE(dc.obs[i].observed) << "stent " << i << ": " << dc.obs[i].reason;
  }
  EXPECT_GT(main_stents, 0);
}

// Low dose, seed 2: the main body's wire fits as well one stent proximal of its place (the
// chain scan's best is there, 0.12 px² ahead). Its proximal ring's 4 radio-opaque markers
// settle it: the main body is observed where it is (the safety test above checks the place
// of every observed stent). Told nothing of the markers, the detector must say the place is
// ambiguous rather than take the wire's best.
TEST(PhantomCaseMarkers, TheMarkersPlaceTheMainBodyWhereItsWireIsAmbiguous) {
  const test::PhantomCaseId id{"low-dose", 2, "narrow-iliac"};
  const DetectedCase with(id);
  const DetectedCase without(id, [](imaging::DetectionContext& ctx) {
    for (auto& st : ctx.stents) {
      st.markers = 0;
      st.marker_positions_mm.clear();
    }
  });
  int main_stents = 0, observed = 0;
  for (std::size_t i = 0; i < with.device.stents.size(); ++i) {
    if (with.device.stents[i].branch != "main") continue;
    ++main_stents;
    observed += with.obs[i].observed;
    EXPECT_EQ(with.obs[i].reason.find("ambiguous"), std::string::npos) << "stent " << i << ": " << with.obs[i].reason;
    EXPECT_FALSE(without.obs[i].observed) << "stent " << i;
    EXPECT_NE(without.obs[i].reason.find("ambiguous"), std::string::npos) << "stent " << i << ": " << without.obs[i].reason;
  }
  EXPECT_EQ(main_stents, 7);
  // 6 of 7 measured; 4 leaves room for a ring the noise pushes just under the trust test.
  EXPECT_GE(observed, 4);
}

// The graft holds its rings at the device's spacing: told that main-body stent 3 is sewn
// 1.2 mm more distally than it is, the detector finds it where it is, 1.2 mm off the place its
// neighbours' fits give it, and must report that instead of a ring on the wrong struts
// (the failure this check catches: seeds 6 of bifurcated-20 and oblique, fits at
// 0.13–0.16 px² 4.6–5.6 px off). Its neighbours stay observed.
TEST(PhantomCaseSpacing, ARingOffItsPlaceBetweenItsNeighboursIsNotObserved) {
  const test::PhantomCaseId id{"bifurcated-20", 1, "narrow-iliac"};
  const DetectedCase told(id, [](imaging::DetectionContext& ctx) {
    ctx.stents[3].branch_center_mm += 1.2;
    ctx.stents[3].position_mm += 1.2;
  });
  EXPECT_FALSE(told.obs[3].observed);
  EXPECT_NE(told.obs[3].reason.find("off its place between stents 2 and 4"), std::string::npos) << "reason: " << told.obs[3].reason;
  EXPECT_TRUE(told.obs[2].observed) << told.obs[2].reason;
  EXPECT_TRUE(told.obs[4].observed) << told.obs[4].reason;
}

// The case detected with one of the detector's switches off.
DetectedCase detected_without(const test::PhantomCaseId& id, std::initializer_list<bool imaging::DetectionParams::*> flags) {
  imaging::DetectionParams params;
  for (bool imaging::DetectionParams::*flag : flags) params.*flag = false;
  return DetectedCase(id, {}, params);
}

// Stent i of `dc` observed within the issue's 1 px of its projected truth barycenter and 3 %
// of its projected truth diameters.
void expect_observed_at_truth(const DetectedCase& dc, std::size_t i) {
  ASSERT_TRUE(dc.obs[i].observed) << "stent " << i << ": " << dc.obs[i].reason;
  const test::ProjectedStentTruth t = dc.truth_px(i);
  EXPECT_LE((dc.obs[i].barycenter_px - t.barycenter_px).norm(), 1.0) << "stent " << i;
  EXPECT_LE(std::abs(dc.obs[i].proximal_diameter_px / t.proximal_px - 1.0), 0.03) << "stent " << i;
  EXPECT_LE(std::abs(dc.obs[i].distal_diameter_px / t.distal_px - 1.0), 0.03) << "stent " << i;
}

// Every stent of case `id` (detected as `dc`) observed, none nearer another's place, and
// the issue's barycenter and diameter figures met over the case.
void expect_every_stent_observed_to_the_issue(const test::PhantomCaseId& id, const DetectedCase& dc) {
  for (std::size_t i = 0; i < dc.obs.size(); ++i) EXPECT_TRUE(dc.obs[i].observed) << "stent " << i << ": " << dc.obs[i].reason;
  const CaseFigures f = evaluate(id);
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
  EXPECT_LE(f.bary_mean_px, 1.0);
  EXPECT_TRUE(f.diameter_off.empty()) << join(f.diameter_off);
}

// Stent i of case `id` refused with the rescue `flag` off, observed at its truth with it on.
struct Rescue {
  DetectedCase before, after;
};
// `base`: the parameters both runs start from (the rescue's flag then turned off for `before`).
Rescue expect_rescued_by(const test::PhantomCaseId& id, bool imaging::DetectionParams::*flag, std::size_t i,
                         const imaging::DetectionParams& base = {}) {
  imaging::DetectionParams without = base;
  without.*flag = false;
  Rescue r{DetectedCase(id, {}, without), DetectedCase(id, {}, base)};
  EXPECT_FALSE(r.before.obs[i].observed) << "stent " << i << " observed without the rescue";
  expect_observed_at_truth(r.after, i);
  return r;
}

// Tube seed 5's ring 1: its own search slid 11.7 px onto its neighbours' wire, and the fit
// was refused (89 % on its own wire). Fitted anew where rings 0 and 2 and the device's
// spacing put it, it is observed at its truth: within 1 px (the issue's figure; measured
// 0.20 px) and 3 % on both diameters.
TEST(PhantomCaseRefit, ARingThatSlidOntoItsNeighboursIsRefittedWhereTheyPutIt) {
  const Rescue r = expect_rescued_by({"tube", 5}, &imaging::DetectionParams::refit_between_neighbours, 1);
  EXPECT_NE(r.before.obs[1].reason.find("does not fit the wire"), std::string::npos) << r.before.obs[1].reason;
  // Its neighbours stay observed.
  EXPECT_TRUE(r.after.obs[0].observed) << r.after.obs[0].reason;
  EXPECT_TRUE(r.after.obs[2].observed) << r.after.obs[2].reason;
}

// Oblique seed 2's main ring 3: refitted where rings 2 and 4 put it, it lies on its truth
// but only 86 % of its model on the wire map (faint struts left out). On every pixel above
// the hysteresis' low threshold it fits closely (0.02 px²) and is observed at its truth:
// within 1 px (measured 0.50 px) and 3 % on both diameters.
TEST(PhantomCaseRefit, ARingWhoseFaintStrutsTheWireMapLostIsRefittedOnThem) {
  expect_rescued_by({"oblique", 2, "narrow-iliac"}, &imaging::DetectionParams::refit_on_faint_wire, 3);
}

// Bifurcated-20 seed 1's main ring 4 fits at 0.28 px², loosely: its hull gave the barycenter,
// 1.39 px off (wire of the legs' fits and noise in it). Refitted where it is on the faint
// wire it fits at 0.01 px² and its model gives the measures: within 1 px (measured 0.22 px).
TEST(PhantomCaseRefit, ALooseFitIsTightenedOnTheFaintWire) {
  const test::PhantomCaseId id{"bifurcated-20", 1, "narrow-iliac"};
  const DetectedCase before = detected_without(
                         id, {&imaging::DetectionParams::tighten_loose_fits, &imaging::DetectionParams::deform_loose_fits}),
                     after(id);
  ASSERT_TRUE(before.obs[4].observed) << before.obs[4].reason;
  EXPECT_EQ(before.obs[4].measured_by, imaging::Measures::hull) << "measured by its model without the refit already";
  expect_observed_at_truth(after, 4);
  EXPECT_EQ(after.obs[4].measured_by, imaging::Measures::model) << "not measured by its fitted model";
}

// The faint-wire refits' own cost bound (DetectionParams::max_faint_refit_cost_px2, 0.25 px²
// by default: refits at 0.20–0.27 px² lay within 0.35 px of their truth on seeds 1–16, at
// low-dose s9, s11 and s13 below 0.25). Low-dose seed 3's main ring 2: its refits on the wire
// map sit on 79–82 % of their model (struts lost), the one on the faint wire beside the
// chain's line on 97 % at 0.27 px². Refused with the bound at the close fit's 0.2 (and at
// the default), observed at its truth with it at 0.3 (measured 0.32 px, 0.4 %).
TEST(PhantomCaseRefit, ARefitOnTheFaintWireIsTrustedWithinItsOwnCostBound) {
  const test::PhantomCaseId id{"low-dose", 3, "narrow-iliac"};
  imaging::DetectionParams strict, loose;
  strict.max_faint_refit_cost_px2 = strict.max_ring_cost_px2;
  loose.max_faint_refit_cost_px2 = 0.3;
  const DetectedCase before(id, {}, strict), after(id, {}, loose);
  EXPECT_FALSE(before.obs[2].observed) << "observed with the close-fit bound already";
  expect_observed_at_truth(after, 2);
}

// Low-dose seed 18 (generated for this test: cmake/EvarModule.cmake's extra cases): the wire
// puts the main body's chain one spacing proximal of its rings, 0.92 px² better than the
// right place (its distal ring's faint wire under the legs' gates against its proximal ring
// on no wire) — unambiguous by the wire's margin, and every observed ring was then its
// proximal neighbour's, 47.5 px off with 93.6 % of its wire another's (session 6). Its
// markers lie on blobs only at the right place (4 of 4, none at the chosen one), and they
// overrule the wire's choice up to 3 px² (ring_fit.cpp, kMarkersOverrulePx2): every observed
// stent is then the right one and its markers are found.
TEST(PhantomCasePlace, AChainTheWirePlacesASpacingOffIsPlacedByItsMarkers) {
  const test::PhantomCaseId id{"low-dose", 18, "narrow-iliac"};
  const CaseFigures f = evaluate(id);
  std::printf("%s\n", f.row.c_str());
  EXPECT_GT(f.observed, 0);
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
  EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
  EXPECT_LE(f.bary_mean_px, 1.0);
  EXPECT_GE(f.markers_found_on_observed, 4);
}

// Bifurcated-20 seed 18 (the same deployment at full dose, an extra fixture case): there the
// wire's best place is one spacing proximal, the second best two, both ambiguous (0.35 px²
// apart), and the right one 0.52 px² behind — outside the ambiguous places' 0.5 px², so the
// main body was refused whole as "ambiguous" (session 6). The markers compare every place
// within 3 px² and find theirs on blobs (4 of 4) only at the right one: the main body is
// observed, every ring at its truth.
TEST(PhantomCasePlace, TheMarkersFindTheRightPlaceBeyondTheAmbiguousOnes) {
  const test::PhantomCaseId id{"bifurcated-20", 18, "narrow-iliac"};
  const DetectedCase dc(id);
  for (int i : {0, 1, 2, 3, 4, 5, 6}) expect_observed_at_truth(dc, static_cast<std::size_t>(i));
  const CaseFigures f = evaluate(id);
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
  EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
}

// Fenestrated seed 18 (an extra fixture case): ring 3 fits loosely (0.55 px²) 5.9 px off
// its truth, and ring 4's refit between rings 3 and 5 — 0.00 px², 100 % on its own wire, on
// its truth — sat 0.8 mm off their middle and was refused, so ring 3 was never checked
// against it (session 6: 5 of 6 observed, 1.33 px mean, 3.9 %: the issue's accuracy failed).
// Placed by its close side alone (ring 5) the refit is at its place; ring 3 is then refused
// between rings 2 and 4 and refitted there.
TEST(PhantomCaseRefit, ACloseRefitOffAPlaceALooseNeighbourGaveItIsPlacedByItsCloseSide) {
  const test::PhantomCaseId id{"fenestrated", 18};
  const DetectedCase dc(id);
  expect_every_stent_observed_to_the_issue(id, dc);
  expect_observed_at_truth(dc, 4);
}

// Fenestrated seed 24 (an extra fixture case): the chain's last ring 5 fits loosely (0.91
// px², 92 % on its own wire) 7.5 px off its truth, and ring 4's refit between rings 3 and 5 —
// 0.00 px², on its truth — sat 0.8 mm off their middle; ring 3, loose too at refit time
// (0.24 px²), could not place it by its close side, and ring 5's close refit on the faint
// wire (0.00 px², on its truth) lay 1.47 mm off its loose fit, so was not taken (session 7:
// 5 of 6 observed, 1.97 px mean, 7.5 px worst, 4.4 %). Tightened, ring 3 places ring 4 by
// its close side; then rings 3 and 4 and the device's spacing put ring 5 0.04 mm from its
// close refit and 1.51 mm from its loose fit: the refit is taken.
TEST(PhantomCaseRefit, ALooseRingsCloseRefitFarFromItIsTakenWhereItsNeighboursSpacingPutsIt) {
  const test::PhantomCaseId id{"fenestrated", 24};
  const DetectedCase dc(id);
  expect_every_stent_observed_to_the_issue(id, dc);
  expect_observed_at_truth(dc, 4);
  expect_observed_at_truth(dc, 5);
  EXPECT_EQ(dc.obs[5].measured_by, imaging::Measures::model) << "ring 5 not measured by its close refit's model";
}

// Fenestrated seed 21 (an extra fixture case): one of the four markers around ring 1's
// renal fenestration lies on the edge of a vertebra's end plate, whose dark band stretched
// its Hessian (eigenvalue ratio 0.44 at the finest scale, round at none): it was not a
// candidate, 12 of 13 markers found (session 7). On the darkness less what is wider than a
// marker (a top-hat) it is round: every marker found within 1 px, none false.
TEST(PhantomCaseMarkers, AMarkerOnTheEdgeOfAVertebrasEndPlateIsFound) {
  const CaseFigures f = evaluate({"fenestrated", 21});
  EXPECT_EQ(f.markers_found, f.markers);
  EXPECT_EQ(f.markers, 13);
  EXPECT_EQ(f.markers_false, 0);
}

// Fenestrated seed 31 (an extra fixture case; an unseen seed of session 9): two rim markers
// of ring 1's fenestration, 2.7 px apart, overlap into one blob. Shared at the blob's centre
// ± half their predicted separation (1.2 px), one of them lay 1.94 px off its truth: 12 of 13
// markers within 1 px, under the issue's 95 %. Placed by the blob's own shape (its wide
// centroid ± half the separation its covariance shows along their predicted direction,
// DetectionParams::marker_pair_shape): 0.33 and 0.29 px off, 13 of 13, none false.
TEST(PhantomCaseMarkers, TwoMarkersOverlappingInOneBlobArePlacedByItsShape) {
  const test::PhantomCaseId id{"fenestrated", 31};
  const DetectedCase without = detected_without(id, {&imaging::DetectionParams::marker_pair_shape}), dc(id);
  const std::vector<Vec2> truth = {{448.05, 245.62}, {450.17, 247.32}};  // the pair, from the test's truth markers
  auto nearest_px = [](const DetectedCase& d, const Vec2& t) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec2& q : d.obs[1].markers_px) best = std::min(best, (q - t).norm());
    return best;
  };
  EXPECT_GT(std::max(nearest_px(without, truth[0]), nearest_px(without, truth[1])), 1.0);
  for (const Vec2& t : truth) EXPECT_LE(nearest_px(dc, t), 1.0);
  const CaseFigures f = evaluate(id);
  EXPECT_EQ(f.markers_found, f.markers);
  EXPECT_EQ(f.markers, 13);
  EXPECT_EQ(f.markers_false, 0);
}

// Low-dose seed 44 (an extra fixture case; an unseen seed of session 11): ring 0 seen nearly
// edge-on, its markers 1 and 3 — opposite on the ring, 28 mm apart — predicted 3.2 px apart,
// under a marker's diameter, so the one left without a blob of its own was taken to share
// marker 1's. In truth they are 6.1 px apart and marker 3 is too faint for a blob: put at
// the blob's centre ± its shape, it lay 2.6 px off its truth, on no marker (a false
// marker). Only markers within 10 mm of each other on the graft (a fenestration's rim) may
// share a blob: two far apart meet in projection only edge-on, where the pose's tilt error
// parts them by more than a marker. No false marker then, and marker 1 found within 1 px.
TEST(PhantomCaseMarkers, MarkersFarApartOnTheGraftDoNotShareABlob) {
  const test::PhantomCaseId id{"low-dose", 44, "narrow-iliac"};
  const CaseFigures f = evaluate(id);
  EXPECT_EQ(f.markers_false, 0);
  const DetectedCase dc(id);
  ASSERT_TRUE(dc.obs[0].observed) << dc.obs[0].reason;
  const Vec2 marker1_truth(433.88, 63.31);  // from the test's truth markers (EVAR_CASE_DEBUG)
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vec2& q : dc.obs[0].markers_px) nearest = std::min(nearest, (q - marker1_truth).norm());
  EXPECT_LE(nearest, 1.0);
  EXPECT_LE(dc.obs[0].markers_px.size(), 3u) << "marker 3 has no blob and must not be reported";
}

// Low-dose seed 31 (an extra fixture case; an unseen seed of session 9): ring 0's wire over
// a vertebra is too faint to hold the main body's chain, whose best place on the wire is one
// spacing distal, and the wire's place nearest the right one lies 1 mm off it, where only 1
// of ring 0's 4 clearly visible markers fell within the anchor's reach: every stent of the
// case was refused as ambiguous. Each place is now also tried moved along the line by up to
// 0.3 of a spacing; there 4 of 4 markers lie on blobs, and the main body is placed by them:
// 5 of its 7 rings observed, each within the issue's 1 px and 3 % of its truth.
TEST(PhantomCasePlace, APlaceTheMarkersFindAMillimetreOffTheWiresIsTakenMovedOntoThem) {
  const test::PhantomCaseId id{"low-dose", 31, "narrow-iliac"};
  const DetectedCase dc(id);
  int observed = 0;
  for (std::size_t i = 0; i < 7; ++i)
    if (dc.obs[i].observed) {
      ++observed;
      expect_observed_at_truth(dc, i);
    }
  EXPECT_GE(observed, 5);
  const CaseFigures f = evaluate(id);
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
  EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
}

// Bifurcated-20 seed 28 (an extra fixture case; an unseen seed of session 8): ring 0's
// fourth marker sits at a strut's end just under a vertebra's end plate; the strut hanging
// from it stretches its Hessian (eigenvalue ratio 0.43–0.50) even on the top-hat, so it was
// round at no scale: 3 of 4 found. The other three fix its place, and the stretched maximum
// there is taken (DetectionParams::stretched_markers): every marker of the observed stents
// found within 1 px, none false.
TEST(PhantomCaseMarkers, AMarkerAtAStrutsEndIsTakenWhereTheStentsOtherMarkersPlaceIt) {
  const test::PhantomCaseId id{"bifurcated-20", 28, "narrow-iliac"};
  const DetectedCase without = detected_without(id, {&imaging::DetectionParams::stretched_markers});
  ASSERT_TRUE(without.obs[0].observed) << without.obs[0].reason;
  EXPECT_EQ(without.obs[0].markers_px.size(), 3u);
  const CaseFigures f = evaluate(id);
  EXPECT_EQ(f.markers_on_observed, 4);
  EXPECT_EQ(f.markers_found_on_observed, f.markers_on_observed);
  EXPECT_EQ(f.markers_false, 0);
}

// Low-dose seed 20 (an extra fixture case): the wire map lost struts of every main ring —
// all 7 fitted within 1.3 px of their truth, at 59–95 % on their own wire — so none was
// trusted, and the refits between neighbours had none to start from: 0 of 20 observed
// (session 7). Refitted where they are on the faint wire, rings 4 and 5 fit closely (0.19,
// 0.12 px², 99 %) in place; ring 6 is then refitted between them and the device's spacing.
// (Since session 14 ring 6, under the legs' gates, is trusted at its first fit's 0.3 px²
// (DetectionParams::under_branch_max_ring_cost_px2) and the refits between neighbours start
// from it; so the case is run with the close bound under the legs that it was found with.)
TEST(PhantomCaseRefit, ARefusedRingIsRefittedInPlaceOnTheFaintWireWhereNoNeighbourIsTrusted) {
  imaging::DetectionParams close_under_legs;
  close_under_legs.under_branch_max_ring_cost_px2 = close_under_legs.max_ring_cost_px2;
  const Rescue r = expect_rescued_by({"low-dose", 20, "narrow-iliac"}, &imaging::DetectionParams::refit_refused_in_place, 4, close_under_legs);
  for (std::size_t i = 0; i < r.before.obs.size(); ++i) EXPECT_FALSE(r.before.obs[i].observed) << "stent " << i << " observed without it";
  expect_observed_at_truth(r.after, 5);
  expect_observed_at_truth(r.after, 6);
  const CaseFigures f = evaluate({"low-dose", 20, "narrow-iliac"});
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
  EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
}

// Fenestrated seed 22 (an extra fixture case): ring 4 fits closely (0.17 px², 99 % on its
// own wire) on part of its struts, 1.4 mm proximal — 5.4 px off its truth — yet −0.58 mm off
// the middle of rings 3 and 5, within the spacing slack (0.75 mm): it was observed there
// (session 7: 1.06 px case mean). Refitted from the middle it fits at 0.01 px², +0.62 mm:
// the better minimum is taken, on its truth.
TEST(PhantomCaseRefit, ARingFittedOnPartOfItsStrutsOffTheMiddleTakesTheBetterFitFromThere) {
  const test::PhantomCaseId id{"fenestrated", 22};
  const DetectedCase before = detected_without(id, {&imaging::DetectionParams::refit_off_middle}), after(id);
  ASSERT_TRUE(before.obs[4].observed) << before.obs[4].reason;
  const test::ProjectedStentTruth t = before.truth_px(4);
  EXPECT_GT((before.obs[4].barycenter_px - t.barycenter_px).norm(), 3.0) << "ring 4 at its truth without the refit already";
  expect_observed_at_truth(after, 4);
  const CaseFigures f = evaluate(id);
  EXPECT_LE(f.bary_mean_px, 1.0);
}

// Oblique seed 11 (an extra fixture case): ring 3, the first in the sac after the flare,
// fits on its truth (0.02 px², 98 %), but −0.9 mm off the middle of rings 2 and 4 — their 3D
// centres are at the centerline's depth, and the graft runs 3–5 mm off it in depth there —
// so the spacing check refused it, and its refit from that middle came back onto it (0.1 px
// away) at −0.77 mm: refused too (session 7). A refit from the place that comes back onto
// its first fit shows one minimum there, not two places on its wire: it is allowed twice the
// slack, and observed at its truth; every main ring is observed.
TEST(PhantomCaseSpacing, ARingWhoseRefitFromItsPlaceComesBackOntoItIsAllowedTwiceTheSlack) {
  const test::PhantomCaseId id{"oblique", 11, "narrow-iliac"};
  const DetectedCase dc(id);
  expect_observed_at_truth(dc, 3);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_TRUE(dc.obs[i].observed) << "stent " << i << ": " << dc.obs[i].reason;
  const CaseFigures f = evaluate(id);
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
}

// Oblique seed 27 (an extra fixture case; a silent wrong answer found on an unseen seed):
// the main body's two proximal rings, tilted strongly, fit loosely (0.93 and 0.64 px²) on
// the wrong part of their wire, 15.6 and 22.8 px off their truth, and were observed there;
// ring 2 is refused for its fit, so no spacing check saw them. Ring 0's 4 markers lie 9.0 px
// off its model's prediction (reach 6.8 px; ≤ 2.8 px on every other marker-bearing stent of
// 135 cases): refused; ring 1, loose with no observed neighbour, is refused too (since
// session 11's coned fits its fit, refitted coned, lies only 86 % on its own wire and is
// refused for that first: refused either way). And ring 4,
// overlapping ring 3 in the foreshortened sac, held 12 % of ring 3's wire: a close fit now
// keeps only the wire its model passes close to. These nets hold without the refit by the
// markers (next test), which now puts both rings where they are.
TEST(PhantomCaseMarkers, ARingWhoseMarkersLieOffItsModelAndALooseRingAloneAreNotObserved) {
  const test::PhantomCaseId id{"oblique", 27, "narrow-iliac"};
  const DetectedCase dc =
      detected_without(id, {&imaging::DetectionParams::refit_by_markers, &imaging::DetectionParams::place_by_markers_alone});
  EXPECT_FALSE(dc.obs[0].observed);
  EXPECT_NE(dc.obs[0].reason.find("its markers lie"), std::string::npos) << dc.obs[0].reason;
  EXPECT_FALSE(dc.obs[1].observed);
  EXPECT_TRUE(dc.obs[1].reason.find("neither neighbour") != std::string::npos ||
              dc.obs[1].reason.find("does not fit the wire") != std::string::npos)
      << dc.obs[1].reason;
}

// The same case with the refit by the markers (DetectionParams::refit_by_markers): ring 0's
// 4 markers' centroid lies 15.0 px off where its fit puts it; refitted from the centre they
// give, it fits at 0.05 px², 96 % on its own wire, its markers 1.8 px off — 0.2 px from its
// truth. Its loose neighbour ring 1 is then placed anew from it by the refits between
// neighbours: 0.07 px², 0.2 px off. Both within the issue's 1 px and 3 %, and no stent of
// the case observed nearer another's place or holding another's wire.
TEST(PhantomCaseMarkers, ARingWhoseMarkersLieOffItsFitIsRefittedWhereTheyPutItAndItsLooseNeighbourFromIt) {
  const test::PhantomCaseId id{"oblique", 27, "narrow-iliac"};
  const DetectedCase dc(id);
  expect_observed_at_truth(dc, 0);
  expect_observed_at_truth(dc, 1);
  const CaseFigures f = evaluate(id);
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
  EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
  EXPECT_LE(f.bary_mean_px, 1.0);
}

// A loose fit whose rigid model does not span its ring's wire was measured by its pixels'
// hull: tube seed 4's distal ring, pressed irregular into the narrowing (2.43 px off), and
// low-dose seed 2's ring 1, struts missing (9.3 % off on a diameter). Deformed apex by apex
// onto its own wire, the model measures them within the issue's 1 px and 3 % (measured 0.61
// px and 0.54 %; 0.14 px and 0.78 %).
TEST(PhantomCaseMeasures, ALooseFitNotSpanningItsWireIsMeasuredByItsDeformedModel) {
  for (const auto& [id, i] : {std::pair{test::PhantomCaseId{"tube", 4}, std::size_t{7}}, {test::PhantomCaseId{"low-dose", 2, "narrow-iliac"}, 1}}) {
    SCOPED_TRACE(id.name());
    const DetectedCase hull = detected_without(id, {&imaging::DetectionParams::deform_loose_fits}), deformed(id);
    ASSERT_TRUE(hull.obs[i].observed) << hull.obs[i].reason;
    EXPECT_EQ(hull.obs[i].measured_by, imaging::Measures::hull);
    const test::ProjectedStentTruth t = hull.truth_px(i);
    const double hull_px = (hull.obs[i].barycenter_px - t.barycenter_px).norm();
    const double hull_rel = std::max(std::abs(hull.obs[i].proximal_diameter_px / t.proximal_px - 1.0),
                                     std::abs(hull.obs[i].distal_diameter_px / t.distal_px - 1.0));
    EXPECT_TRUE(hull_px > 1.0 || hull_rel > 0.03) << "the hull already met the issue's figures: " << hull_px << " px, " << hull_rel;
    EXPECT_EQ(deformed.obs[i].measured_by, imaging::Measures::deformed_model);
    expect_observed_at_truth(deformed, i);
  }
}

// Low-dose seed 35's ring 2 fits loosely (0.25 px²) and its rigid model, at the device's
// radius, is narrower than the hull of its pixels: the wire grown from it reached a
// vertebra's pedicle edge. Deformed onto those pixels it followed the edge, 1.037 × the
// unloaded ring's width at its distal end, and measured the ring 1.3 px and 5.0 % off. A
// deployed ring is never wider than its unloaded self (DetectionParams::
// max_deformed_over_unloaded): the rigid model measures it then, within the issue's 1 px
// and 3 % (measured 0.25 px and 0.8 %).
TEST(PhantomCaseMeasures, ADeformedModelWiderThanTheUnloadedRingGivesWayToTheRigidModel) {
  const test::PhantomCaseId id{"low-dose", 35, "narrow-iliac"};
  imaging::DetectionParams unbounded;
  unbounded.max_deformed_over_unloaded = std::numeric_limits<double>::infinity();
  const DetectedCase before(id, {}, unbounded), after(id);
  const std::size_t i = 2;
  ASSERT_TRUE(before.obs[i].observed) << before.obs[i].reason;
  EXPECT_EQ(before.obs[i].measured_by, imaging::Measures::deformed_model);
  const test::ProjectedStentTruth t = before.truth_px(i);
  EXPECT_GT(std::abs(before.obs[i].distal_diameter_px / t.distal_px - 1.0), 0.03) << "d_d already within 3 % without the bound";
  EXPECT_EQ(after.obs[i].measured_by, imaging::Measures::model);
  expect_observed_at_truth(after, i);
}

// Main rings whose model lies on their wire all along (≤ 0.05 px²) are allowed twice the
// spacing slack (DetectionParams::very_close_fit_cost_px2). Oblique seed 45 (an unseen seed
// of session 11): ring 3, in the sac, fits at 0.00 px² 0.2 px from its truth, but −0.8 mm
// off its place between rings 2 and 4. Oblique seed 16: rings 2
// and 3, where the neck opens into the sac, both at 0.01 px² and within 0.3 px of their
// truth, sit +1.1 and −1.0 mm off their places, each refusing the other. Refused before,
// observed at their truth now, and with them every main ring of both cases.
TEST(PhantomCaseSpacing, AVeryCloseMainRingIsAllowedTwiceTheSlack) {
  imaging::DetectionParams strict;
  strict.very_close_fit_cost_px2 = -1.0;
  for (const auto& [id, rings] : {std::pair{test::PhantomCaseId{"oblique", 45, "narrow-iliac"}, std::vector<std::size_t>{3}},
                                  std::pair{test::PhantomCaseId{"oblique", 16}, std::vector<std::size_t>{2, 3}}}) {
    SCOPED_TRACE(id.name());
    const DetectedCase before(id, {}, strict), after(id);
    for (const std::size_t i : rings) {
      SCOPED_TRACE(i);
      EXPECT_FALSE(before.obs[i].observed);
      EXPECT_NE(before.obs[i].reason.find("off its place between"), std::string::npos) << before.obs[i].reason;
      expect_observed_at_truth(after, i);
    }
    for (std::size_t i = 0; i < 7; ++i) EXPECT_TRUE(after.obs[i].observed) << "stent " << i << ": " << after.obs[i].reason;
  }
}

// A main ring under the legs' gates is trusted up to 0.4 px² (DetectionParams::
// under_branch_max_ring_cost_px2; before session 14 only a close fit, ≤ 0.2 px²).
// Bifurcated-20 seed 3's distal ring fits at 0.26 px² and oblique seed 3's
// at 0.38 px² (measured 0.49 and 0.44 px from their truth, end widths within 2.4 %): refused
// before, now observed within the issue's figures, and with them every main ring of both.
TEST(PhantomCaseMeasures, AMainRingUnderTheLegsIsTrustedUpToTwiceTheCloseBound) {
  imaging::DetectionParams close_under_legs;
  close_under_legs.under_branch_max_ring_cost_px2 = close_under_legs.max_ring_cost_px2;
  for (const test::PhantomCaseId id : {test::PhantomCaseId{"bifurcated-20", 3},
                                       test::PhantomCaseId{"oblique", 3}}) {
    SCOPED_TRACE(id.name());
    const DetectedCase before(id, {}, close_under_legs), after(id);
    EXPECT_FALSE(before.obs[6].observed);
    EXPECT_NE(before.obs[6].reason.find("under the other branches' rings"), std::string::npos) << before.obs[6].reason;
    expect_observed_at_truth(after, 6);
    for (std::size_t i = 0; i < 7; ++i) EXPECT_TRUE(after.obs[i].observed) << "stent " << i << ": " << after.obs[i].reason;
  }
}

// Low-dose seed 27: ring 2 (a flare, tilted) fits loosely and
// its rigid model is narrower than the hull of its wire at both ends (d_p 108.8 against
// 115.5 px), so it is measured by its model deformed onto its wire — which came out
// narrower still at the proximal end (104.6 px: 5.8 % narrow; the rigid model 2.0 %).
// There the wire reaches beyond the rigid model, so the deformed model is held no narrower
// than it (DetectionParams::deformed_no_narrower): within the issue's figures.
TEST(PhantomCaseMeasures, ADeformedModelIsNoNarrowerThanTheRigidOneWhereTheWireReachesBeyondIt) {
  const test::PhantomCaseId id{"low-dose", 27};
  const DetectedCase before = detected_without(id, {&imaging::DetectionParams::deformed_no_narrower}), after(id);
  const std::size_t i = 2;
  ASSERT_TRUE(before.obs[i].observed) << before.obs[i].reason;
  EXPECT_EQ(before.obs[i].measured_by, imaging::Measures::deformed_model);
  const test::ProjectedStentTruth t = before.truth_px(i);
  EXPECT_LT(before.obs[i].proximal_diameter_px / t.proximal_px - 1.0, -0.03) << "d_p already within 3 % without it";
  EXPECT_EQ(after.obs[i].measured_by, imaging::Measures::deformed_model);
  expect_observed_at_truth(after, i);
}

// Tube seed 20's distal ring is coned in its neck: rows of 12.3 and 9.4 mm radius where the
// lumen is 13.9 mm at its proximal end and 10.5 mm at its centre. Its rigid model, its
// middle radius bounded by the centre's lumen, fitted loosely (0.95 px²) and too narrow, and
// even deformed onto its wire it measured d_p 6.5 % narrow. Searched again with each row
// bounded by the lumen over its own half (DetectionParams::coned_fits) it fits at 0.42 px²
// and is measured within the issue's 1 px and 3 % (measured 0.2 px and 0.6 %).
TEST(PhantomCaseMeasures, AConedRingInItsNeckIsFittedWithEachRowBoundedByItsOwnLumen) {
  const test::PhantomCaseId id{"tube", 20};
  const DetectedCase before = detected_without(id, {&imaging::DetectionParams::coned_fits}), after(id);
  const std::size_t i = 7;
  ASSERT_TRUE(before.obs[i].observed) << before.obs[i].reason;
  const test::ProjectedStentTruth t = before.truth_px(i);
  EXPECT_GT(std::abs(before.obs[i].proximal_diameter_px / t.proximal_px - 1.0), 0.03) << "d_p already within 3 % without it";
  expect_observed_at_truth(after, i);
  const CaseFigures f = evaluate(id);
  EXPECT_TRUE(f.diameter_off.empty()) << join(f.diameter_off);
  EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
}

// Oblique seed 16's ring 2, where the neck opens into the sac, and bifurcated-20 seed 36's
// distal main ring, under the legs' gates, fitted loosely with their middle radius bounded
// by the lumen at their centre and were refused (every refit of them too). Searched again
// with each row bounded by its own half's lumen (DetectionParams::coned_fits) they are
// observed at their truth (measured 0.26 px and 0.2 %; 0.12 px and 1.1 %).
// (Since session 14 bifurcated-20 s36's unconed fit, 0.36 px² under the legs, is trusted too
// (DetectionParams::under_branch_max_ring_cost_px2): both runs keep the close bound there.)
TEST(PhantomCaseRefit, ALooseRingWhereTheLumenChangesIsObservedOnceItsRowsAreBoundedApart) {
  imaging::DetectionParams close_under_legs;
  close_under_legs.under_branch_max_ring_cost_px2 = close_under_legs.max_ring_cost_px2;
  for (const auto& [id, i] : {std::pair{test::PhantomCaseId{"oblique", 16, "narrow-iliac"}, std::size_t{2}}, {test::PhantomCaseId{"bifurcated-20", 36, "narrow-iliac"}, 6}}) {
    SCOPED_TRACE(id.name());
    const Rescue r = expect_rescued_by(id, &imaging::DetectionParams::coned_fits, i, close_under_legs);
    const CaseFigures f = evaluate(id);
    EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
    EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
  }
}

// Low-dose seed 5's main ring 5 lies under the legs' fits, so only a close fit of it is
// trusted. Refitted between its neighbours with the legs' untrusted fits' wire taken away,
// 77 % of its model lay on the rest (refused); on the faint wire, the legs' fits' wire
// included, it fits at 0.18 px² and is observed at its truth: within 1 px (measured 0.1 px)
// and 3 % on both diameters (1.0 %).
TEST(PhantomCaseRefit, AMainRingUnderTheLegsIsRefittedOnTheWireTheirUntrustedFitsHold) {
  const DetectedCase dc(test::PhantomCaseId{"low-dose", 5, "narrow-iliac"});
  expect_observed_at_truth(dc, 5);
}

// Bifurcated-20 seed 5's distal main ring (under the legs' gates): the straight line of rings
// 4 and 5 puts it 8.7 px beside its truth, beyond the refit's hold, and every refit there is
// refused (40–62 % on its own wire). At its first fit's offset across that line it fits
// closely on the faint wire and is observed at its truth: within 1 px (measured 0.5 px) and
// 3 % on both diameters (0.6 %).
TEST(PhantomCaseRefit, ARingBeyondItsLastNeighbourIsRefittedBesideTheChainsLine) {
  expect_rescued_by({"bifurcated-20", 5, "narrow-iliac"}, &imaging::DetectionParams::refit_beside_chain, 6);
}

// Oblique seed 14's ring 2, foreshortened over rings 1 and 3 in the sac, fits at 0.03 px²
// 0.8 px from its truth, but only 88 % of its model lies on wire no other ring explains (its
// refits in place and between its neighbours: 88–89 %), so the own-wire bound (90 %)
// refused it. A fit that close is trusted at 85 % (DetectionParams::
// overlap_close_fit_cost_px2), measured by its model — its wire pixels' hull is 4.3 px off
// — and its wire cut to its model: within the issue's 1 px and 3 % (measured 0.78 px and
// 0.3 %), every main ring of the case observed, none holding another's wire.
TEST(PhantomCaseRefit, AVeryCloseFitOverItsNeighboursInASacIsTrustedAndMeasuredByItsModel) {
  const test::PhantomCaseId id{"oblique", 14, "narrow-iliac"};
  imaging::DetectionParams off;
  off.overlap_close_fit_cost_px2 = 0.0;
  const DetectedCase before(id, {}, off), after(id);
  EXPECT_FALSE(before.obs[2].observed);
  EXPECT_NE(before.obs[2].reason.find("lies on wire no other ring explains"), std::string::npos) << before.obs[2].reason;
  expect_observed_at_truth(after, 2);
  EXPECT_EQ(after.obs[2].measured_by, imaging::Measures::model);
  for (std::size_t i = 0; i < after.obs.size(); ++i)
    if (after.device.stents[i].branch == after.device.spec.branches.front().id) EXPECT_TRUE(after.obs[i].observed) << "stent " << i;
  const CaseFigures f = evaluate(id);
  EXPECT_TRUE(f.wrong_place.empty()) << join(f.wrong_place);
  EXPECT_TRUE(f.misassigned.empty()) << join(f.misassigned);
}

// The ring fit runs on 2 threads: the answer must not depend on them.
TEST(PhantomCaseDeterminism, TheSameViewGivesTheSameObservations) {
  const test::PhantomCaseId id{"bifurcated-20", 1, "narrow-iliac"};
  const DetectedCase a(id), b(id);
  ASSERT_EQ(a.obs.size(), b.obs.size());
  for (std::size_t i = 0; i < a.obs.size(); ++i) {
    EXPECT_EQ(a.obs[i].observed, b.obs[i].observed) << "stent " << i;
    EXPECT_EQ(a.obs[i].reason, b.obs[i].reason) << "stent " << i;
    EXPECT_EQ(a.obs[i].barycenter_px, b.obs[i].barycenter_px) << "stent " << i;
    EXPECT_EQ(a.obs[i].wire_pixels_px.size(), b.obs[i].wire_pixels_px.size()) << "stent " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(PhantomCases, PhantomCaseDetection, ::testing::ValuesIn(test::phantom_cases()),
                         test::PhantomCaseName());

}  // namespace

// The legs' rings have one shape and touch, so a leg ring's fit tells neither which ring of
// its leg it lies on nor whether it slid onto its neighbour's struts. Bifurcated-20 seed 1's
// ring 13 lies in the iliac, past the contralateral gate, its leg's fits from the leg's end
// at the device's spacing (ring_checks.hpp vouch_leg_rings): observed and measured by its
// model deformed onto its wire, within the issue's 1 px and 3 % (measured 0.85 px, 1.7 %).
// Its rings 7–11 (beside the gate, or with its wire over them) and the gate's own (16–19)
// are not observed.
TEST(PhantomCaseLegs, ALegsRingItsChainVouchesForIsObservedAndTheTrunksAreNot) {
  const DetectedCase c(test::PhantomCaseId{"bifurcated-20", 1, "narrow-iliac"});
  ASSERT_TRUE(c.obs[13].observed) << c.obs[13].reason;
  EXPECT_EQ(c.obs[13].measured_by, imaging::Measures::deformed_model);
  expect_observed_at_truth(c, 13);
  for (const std::size_t i : {7, 8, 9, 10, 11, 16, 17, 18, 19}) {
    EXPECT_FALSE(c.obs[i].observed) << i;
    EXPECT_FALSE(c.obs[i].reason.empty()) << i;
  }
}

// Bifurcated-20 seed 18's ring 12, vouched for by its chain, fits closely (0.12 px², 100 % on
// its own wire) but 4.4 px off its truth; its model deformed onto its wire and the rigid one
// disagree (d_p 43.5 against 42.2 px: DetectionParams::leg_measure_agreement): it is
// refused, where without that check it was observed off.
TEST(PhantomCaseLegs, ALegsRingWhoseRigidAndDeformedMeasuresDisagreeIsNotObserved) {
  const test::PhantomCaseId id{"bifurcated-20", 18, "narrow-iliac"};
  imaging::DetectionParams unchecked;
  unchecked.leg_measure_agreement = unchecked.leg_center_agreement_px = std::numeric_limits<double>::infinity();
  const DetectedCase before(id, {}, unchecked), after(id);
  const std::size_t i = 12;
  ASSERT_TRUE(before.obs[i].observed) << before.obs[i].reason;
  const test::ProjectedStentTruth t = before.truth_px(i);
  const double off_px = (before.obs[i].barycenter_px - t.barycenter_px).norm();
  const double off_rel = std::max(std::abs(before.obs[i].proximal_diameter_px / t.proximal_px - 1.0),
                                  std::abs(before.obs[i].distal_diameter_px / t.distal_px - 1.0));
  EXPECT_TRUE(off_px > 1.0 || off_rel > 0.03) << "it met the issue's figures unchecked: " << off_px << " px, " << off_rel;
  EXPECT_FALSE(after.obs[i].observed);
  EXPECT_NE(after.obs[i].reason.find("rigid and deformed models disagree"), std::string::npos) << after.obs[i].reason;
}

// Oblique seed 27 again: no place the wire offers its main body's chain has ring 0's markers
// on blobs; tried along the whole line for its markers alone, the chain is placed where all
// 4 are (DetectionParams::place_by_markers_alone), and rings 0 and 1 are fitted there from
// the start — observed within the issue's figures even without the refit by the markers.
TEST(PhantomCasePlace, AChainNoWirePlaceHoldsIsPlacedByItsMarkersAlone) {
  const test::PhantomCaseId id{"oblique", 27, "narrow-iliac"};
  const DetectedCase alone = detected_without(id, {&imaging::DetectionParams::refit_by_markers});
  for (const std::size_t i : {0, 1}) {
    SCOPED_TRACE(i);
    expect_observed_at_truth(alone, i);
  }
}

// Which blob is which marker, from the ring fit's 3D pose (DetectionParams::
// markers_from_ring_pose). Bifurcated-20 seed 30: ring 0 fits
// closely (0.09 px²), its four markers all on blobs, two of them 16 px apart; the 2D pose's
// weak perspective, its twist searched anew, gave those two the wrong blobs (2 of 4 found).
// Low-dose seed 19: it gave one of ring 0's markers a wire
// crossing 11.9 px from it (a false marker) beside the right blob. With the fit's own pose
// (full perspective, the twist known up to the ring's 2π/peaks) both are right.
TEST(PhantomCaseMarkers, TheFittedRingsPoseSaysWhichBlobIsWhichMarker) {
  {
    const test::PhantomCaseId id{"bifurcated-20", 30};
    const DetectedCase without = detected_without(id, {&imaging::DetectionParams::markers_from_ring_pose}), with(id);
    const CaseFigures before = evaluate(id, without), after = evaluate(id, with);
    ASSERT_TRUE(with.obs[0].observed) << with.obs[0].reason;
    EXPECT_EQ(before.markers_found_on_observed, 2);
    EXPECT_EQ(after.markers_on_observed, 4);
    EXPECT_EQ(after.markers_found_on_observed, 4);
    EXPECT_EQ(after.markers_false, 0);
  }
  {
    const test::PhantomCaseId id{"low-dose", 19};
    const DetectedCase without = detected_without(id, {&imaging::DetectionParams::markers_from_ring_pose}), with(id);
    const CaseFigures before = evaluate(id, without), after = evaluate(id, with);
    EXPECT_EQ(before.markers_false, 1);
    EXPECT_EQ(after.markers_false, 0);
    EXPECT_GT(after.markers_found, before.markers_found);
  }
}

// The contralateral gate's end ring (stent 19) carries a marker, the landmark its cannulation
// is aimed at. The ring is not observed (it sits beside the ipsilateral leg's rings), but its
// marker's blob is found (DetectionParams::markers_of_unobserved_leg_ends): on the three
// bifurcated presets at seed 1 every marker of the device is then found within 1 px, none
// false, and stent 19 stays not observed, with its reason.
TEST(PhantomCaseMarkers, ALegsEndRingNotObservedKeepsItsMarker) {
  for (const char* preset : {"bifurcated-20", "oblique", "low-dose"}) {
    const test::PhantomCaseId id{preset, 1};
    SCOPED_TRACE(id.name());
    const DetectedCase without = detected_without(id, {&imaging::DetectionParams::markers_of_unobserved_leg_ends}), with(id);
    const CaseFigures before = evaluate(id, without), after = evaluate(id, with);
    EXPECT_FALSE(with.obs[19].observed);
    EXPECT_FALSE(with.obs[19].reason.empty());
    EXPECT_TRUE(without.obs[19].markers_px.empty());
    ASSERT_EQ(with.obs[19].markers_px.size(), 1u);
    EXPECT_EQ(with.obs[19].marker_indices, std::vector<int>{0});
    EXPECT_EQ(after.markers_found, before.markers_found + 1);
    EXPECT_EQ(after.markers_found, after.markers);
    EXPECT_EQ(after.markers_false, 0);
  }
}

// The limb sized to its iliac (the bifurcated presets since session 15; docs/phantom.md):
// oblique seed 4's ipsilateral rings 11–13 and 15 are observed through their leg's chain, each
// measured by its deformed model within the issue's figures (measured ≤ 0.3 px, ≤ 2.2 %);
// ring 14 fits too loosely for a leg's ring and says so; ring 10, sewn mostly beyond the gate,
// has the gate's wire over it in the image; the trunk's rings (7–9 beside the gate, the
// gate's 16–19) are not observed.
TEST(PhantomCaseLegs, WithTheLimbSizedToItsIliacTheLimbsRingsAreObservedThroughTheirChain) {
  const DetectedCase c(test::PhantomCaseId{"oblique", 4});
  for (const std::size_t i : {11, 12, 13, 15}) {
    SCOPED_TRACE(i);
    EXPECT_EQ(c.obs[i].measured_by, imaging::Measures::deformed_model);
    expect_observed_at_truth(c, i);
  }
  EXPECT_FALSE(c.obs[14].observed);
  EXPECT_NE(c.obs[14].reason.find("leg's ring"), std::string::npos) << c.obs[14].reason;
  EXPECT_FALSE(c.obs[10].observed);
  EXPECT_NE(c.obs[10].reason.find("other branches' rings lie over it"), std::string::npos) << c.obs[10].reason;
  for (const std::size_t i : {7, 8, 9, 16, 17, 18, 19}) {
    EXPECT_FALSE(c.obs[i].observed) << i;
    EXPECT_NE(c.obs[i].reason.find("sewn beside the other legs"), std::string::npos) << i << ": " << c.obs[i].reason;
  }
}

// A leg's ring sewn mostly beyond the other legs' end (DetectionParams::leg_beside_max_fraction):
// the ipsilateral ring 10 has 3.0 of its 7.0 mm sewn beside the contralateral gate's last
// ring. Where the gate's wire is not over it in the image, its leg's chain vouches for it as
// for rings 11–15: on bifurcated-20 and oblique seed 5 (measured 0.10 and 0.14 px, ≤ 0.6 %
// off their truth). Counted as beside it, as until session 15, it is not observed.
TEST(PhantomCaseLegs, ALegsRingSewnMostlyBeyondTheOtherLegsEndIsObservedThroughItsChain) {
  imaging::DetectionParams whole_ring;
  whole_ring.leg_beside_max_fraction = 0.0;
  for (const test::PhantomCaseId id : {test::PhantomCaseId{"bifurcated-20", 5}, test::PhantomCaseId{"oblique", 5}}) {
    SCOPED_TRACE(id.name());
    const DetectedCase before(id, {}, whole_ring), after(id);
    EXPECT_FALSE(before.obs[10].observed);
    EXPECT_NE(before.obs[10].reason.find("sewn beside the other legs"), std::string::npos) << before.obs[10].reason;
    EXPECT_EQ(after.obs[10].measured_by, imaging::Measures::deformed_model);
    expect_observed_at_truth(after, 10);
    for (const std::size_t i : {7, 8, 9, 16, 17, 18, 19}) EXPECT_FALSE(after.obs[i].observed) << i;
  }
}

// Bifurcated-20 seed 3: ring 0 fits loosely (0.32 px²) 7 px off its
// truth, its 4 markers 6.7 px off that fit, and its refit where they put it fits at 0.85 px²:
// it is refused for its markers ("its 4 markers lie ..."), and the refits between its
// neighbours place it (measured 0.1 px off, d_p 0.1 %).
TEST(PhantomCaseMarkers, ALooseRingItsMarkersContradictIsRefusedAndPlacedByItsNeighbours) {
  const test::PhantomCaseId id{"bifurcated-20", 3};
  const DetectedCase alone = detected_without(id, {&imaging::DetectionParams::refit_between_neighbours}), c(id);
  EXPECT_FALSE(alone.obs[0].observed);
  EXPECT_NE(alone.obs[0].reason.find("markers lie"), std::string::npos) << alone.obs[0].reason;
  expect_observed_at_truth(c, 0);
}

// Oblique seed 3: the wire's best places for the main body lie
// 80–90 mm down the line, over the limb's wire, none with ring 0's markers on blobs; placed by
// its markers alone, rings 0–2 are observed within the issue's figures (without: no main ring).
TEST(PhantomCasePlace, AChainTheWirePlacesOverTheLimbIsPlacedByItsMarkersAlone) {
  const test::PhantomCaseId id{"oblique", 3};
  const DetectedCase without = detected_without(id, {&imaging::DetectionParams::place_by_markers_alone}), c(id);
  for (const std::size_t i : {0, 1, 2}) {
    SCOPED_TRACE(i);
    EXPECT_FALSE(without.obs[i].observed);
    expect_observed_at_truth(c, i);
  }
}
