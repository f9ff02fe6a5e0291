// Every case the fixture generates is a complete case folder (FORMATS.md) that io reads
// back: the contract the case-based suites of every module rely on.
#include <gtest/gtest.h>

#include "io/json_io.hpp"
#include "support/phantom_cases.hpp"

using namespace evar;

class GeneratedCase : public ::testing::TestWithParam<test::PhantomCaseId> {};

TEST_P(GeneratedCase, IsACompleteCaseFolderWithItsTruth) {
  const test::PhantomCaseId& id = GetParam();
  const io::CaseSpec spec = io::load_case(id.case_json());
  ASSERT_EQ(spec.views.size(), 1u);
  ASSERT_TRUE(spec.views[0].projection_matrix.has_value());
  ASSERT_TRUE(spec.truth_file.has_value());
  const io::DeviceSpec device = io::read_device(spec.device_file);
  const io::TruthSpec truth = io::read_truth(*spec.truth_file);
  // One truth stent per device stent, in device order.
  ASSERT_EQ(truth.stents.size(), device.stents.size());
  for (std::size_t i = 0; i < truth.stents.size(); ++i) EXPECT_EQ(truth.stents[i].index, static_cast<int>(i));
  for (const char* f : {"lumen.vtp", "centerline.vtp", "view0.png", "preview.png", "phantom.json"})
    EXPECT_TRUE(std::filesystem::is_regular_file(id.dir() / f)) << id.dir() / f;
}

INSTANTIATE_TEST_SUITE_P(PhantomCases, GeneratedCase, ::testing::ValuesIn(test::phantom_cases()),
                         test::PhantomCaseName());
