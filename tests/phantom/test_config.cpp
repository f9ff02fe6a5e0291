#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "phantom/anatomy.hpp"
#include "phantom/config.hpp"
#include "../io/scratch_dir.hpp"  // evar::test::error_of

using namespace evar;
using namespace evar::phantom;
using evar::test::error_of;

namespace {

std::string preset(const std::string& name) { return preset_path(EVAR_DATA_DIR, name); }

std::string temp_json(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("evar_phantom_" + name + ".json");
  std::ofstream(p) << text;
  return p.string();
}

TEST(PhantomConfig, EveryPresetLoadsAndValidates) {
  for (const char* name : {"bifurcated-20", "fenestrated", "tube", "oblique", "low-dose"}) {
    const PhantomConfig c = load_config(preset(name), "", std::nullopt);
    EXPECT_EQ(c.name, name);
    EXPECT_NO_THROW(validate(c.anatomy, name));
    // REFERENCES.md mobile C-arm, binned 2×2: the field of view of 1536 × 0.194 mm.
    EXPECT_DOUBLE_EQ(c.view.carm.source_to_detector_mm, 1020.0);
    EXPECT_DOUBLE_EQ(c.view.carm.source_to_isocenter_mm, 530.0);
    EXPECT_NEAR(c.view.carm.width_px * c.view.carm.pixel_pitch_mm, 1536 * 0.194, 1e-9);
  }
}

TEST(PhantomConfig, RangesAreDrawnFromTheSeed) {
  const PhantomConfig a = load_config(preset("bifurcated-20"), "", 5);
  const PhantomConfig b = load_config(preset("bifurcated-20"), "", 5);
  const PhantomConfig c = load_config(preset("bifurcated-20"), "", 6);
  EXPECT_EQ(config_to_json(a), config_to_json(b));
  EXPECT_NE(a.anatomy.sac_max_diameter_mm, c.anatomy.sac_max_diameter_mm);
  EXPECT_GE(a.anatomy.neck_length_mm, 20.0);  // the preset's range [20, 30]
  EXPECT_LE(a.anatomy.neck_length_mm, 30.0);
}

TEST(PhantomConfig, ObliqueAnglesInTheirRangesWithBothSigns) {
  bool lao = false, rao = false, cran = false, caud = false;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    const io::CarmParams v = load_config(preset("oblique"), "", seed).view.carm;
    EXPECT_GE(std::abs(v.primary_angle_deg), 20.0);
    EXPECT_LE(std::abs(v.primary_angle_deg), 35.0);
    EXPECT_GE(std::abs(v.secondary_angle_deg), 10.0);
    EXPECT_LE(std::abs(v.secondary_angle_deg), 20.0);
    (v.primary_angle_deg > 0 ? lao : rao) = true;
    (v.secondary_angle_deg > 0 ? cran : caud) = true;
  }
  // 16 fair coin flips all equal has probability 2·2^-16 per angle.
  EXPECT_TRUE(lao && rao && cran && caud);
}

TEST(PhantomConfig, ParamsFilePatchesThePreset) {
  const std::string patch = temp_json("patch", R"({"anatomy": {"sac_max_diameter_mm": 58}, "render": {"noise": false}})");
  const PhantomConfig base = load_config(preset("bifurcated-20"), "", 3);
  const PhantomConfig c = load_config(preset("bifurcated-20"), patch, 3);
  EXPECT_DOUBLE_EQ(c.anatomy.sac_max_diameter_mm, 58.0);
  EXPECT_FALSE(c.render.noise);
  // Other draws are unchanged: one number is drawn per key whether it is set or not.
  EXPECT_DOUBLE_EQ(c.anatomy.neck_length_mm, base.anatomy.neck_length_mm);
  EXPECT_DOUBLE_EQ(c.anatomy.bifurcation_angle_deg, base.anatomy.bifurcation_angle_deg);
}

// The bifurcated presets' ipsilateral limb ends in a 20 mm ring, which the device's sizing
// (10–25 % oversizing) puts in a 15–18 mm iliac; until session 15 the presets drew it at
// 11–13 mm (54–82 % oversized, the limb's rings interleaved: docs/phantom.md).
TEST(PhantomConfig, TheBifurcatedPresetsDrawAnIliacTheLimbFits) {
  for (const char* name : {"bifurcated-20", "oblique", "low-dose"})
    for (const int seed : {1, 2, 3, 4, 5, 6, 7, 8}) {
      const PhantomConfig c = load_config(preset(name), "", seed);
      EXPECT_NO_THROW(validate(c.anatomy, name));
      EXPECT_GE(c.anatomy.right_iliac_diameter_mm, 15.0);
      EXPECT_LE(c.anatomy.right_iliac_diameter_mm, 18.0);
      const double oversize = 20.0 / c.anatomy.right_iliac_diameter_mm - 1.0;
      EXPECT_GE(oversize, 0.10) << name << " seed " << seed;
      EXPECT_LE(oversize, 0.34) << name << " seed " << seed;
      EXPECT_GE(c.anatomy.distal_aorta_diameter_mm, c.anatomy.right_iliac_diameter_mm);
    }
}

// data/phantom/patches/narrow-iliac.json draws the bifurcated presets as they were until
// session 15 (the regression cases found on them keep their situation): the right iliac at
// 11–13 mm and the distal aorta as random_anatomy draws it (the key removed: a merge patch's
// null), which is what the presets did not set then; no other draw changes.
TEST(PhantomConfig, TheNarrowIliacPatchDrawsTheFormerPresets) {
  const std::string patch = std::string(EVAR_DATA_DIR) + "/phantom/patches/narrow-iliac.json";
  for (const char* name : {"bifurcated-20", "oblique", "low-dose"})
    for (const int seed : {1, 2, 3, 4}) {
      const PhantomConfig base = load_config(preset(name), "", seed), c = load_config(preset(name), patch, seed);
      EXPECT_NO_THROW(validate(c.anatomy, name));
      EXPECT_GE(c.anatomy.right_iliac_diameter_mm, 11.0);
      EXPECT_LE(c.anatomy.right_iliac_diameter_mm, 13.0);
      EXPECT_DOUBLE_EQ(c.anatomy.distal_aorta_diameter_mm, random_anatomy(seed).distal_aorta_diameter_mm);
      EXPECT_DOUBLE_EQ(c.anatomy.left_iliac_diameter_mm, base.anatomy.left_iliac_diameter_mm);
      EXPECT_DOUBLE_EQ(c.anatomy.neck_diameter_mm, base.anatomy.neck_diameter_mm);
      EXPECT_DOUBLE_EQ(c.view.carm.primary_angle_deg, base.view.carm.primary_angle_deg);
    }
}

TEST(PhantomConfig, ResolvedRecipeReloadsToTheSameCase) {
  const PhantomConfig a = load_config(preset("oblique"), "", 9);
  const std::string file = temp_json("resolved", config_to_json(a));
  const PhantomConfig b = load_config(file, "", std::nullopt);
  EXPECT_EQ(config_to_json(a), config_to_json(b));
}

TEST(PhantomConfig, BadInputNamesFileAndKey) {
  const std::string typo = temp_json("typo", R"({"anatomy": {"sac_diameter_mm": 50}})");
  const std::string msg = error_of([&] { load_config(preset("tube"), typo, std::nullopt); });
  EXPECT_NE(msg.find("anatomy.sac_diameter_mm"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  const std::string range = temp_json("range", R"({"view": {"primary_angle_deg": [30, 20]}})");
  EXPECT_NE(error_of([&] { load_config(preset("tube"), range, std::nullopt); }).find("view.primary_angle_deg"),
            std::string::npos);
  const std::string bad = temp_json("bad", R"({"anatomy": {"sac_max_diameter_mm": 10}})");
  EXPECT_NE(error_of([&] { load_config(preset("tube"), bad, std::nullopt); }).find("sac_max_diameter_mm"),
            std::string::npos);
  EXPECT_NE(error_of([] { preset_path(EVAR_DATA_DIR, "no-such-preset"); }).find("bifurcated-20"), std::string::npos);
}

}  // namespace
