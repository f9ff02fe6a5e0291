#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "imaging/parallel.hpp"

namespace evar::imaging {
namespace {

TEST(ForEachIndex, VisitsEveryIndexOnceWithWorkersWithinTheCount) {
  constexpr std::size_t kN = 1000;
  std::vector<std::atomic<int>> visits(kN);
  std::atomic<bool> worker_in_range{true};
  const std::size_t workers = worker_count(kN);
  for_each_index(kN, [&](std::size_t k, std::size_t worker) {
    ++visits[k];
    if (worker >= workers) worker_in_range = false;
  });
  for (std::size_t k = 0; k < kN; ++k) EXPECT_EQ(visits[k].load(), 1) << k;
  EXPECT_TRUE(worker_in_range.load());
}

// A loop inside another's item runs inline, on the item's thread, as worker 0: the outer
// loop already has every core (search_once's descents inside the ring fits' loop).
TEST(ForEachIndex, InsideAnotherRunsInlineOnTheCallingThread) {
  constexpr std::size_t kOuter = 8, kInner = 50;
  std::vector<std::atomic<int>> visits(kOuter * kInner);
  std::atomic<bool> inline_everywhere{true};
  for_each_index(kOuter, [&](std::size_t i, std::size_t) {
    const std::thread::id mine = std::this_thread::get_id();
    for_each_index(kInner, [&](std::size_t k, std::size_t worker) {
      ++visits[i * kInner + k];
      if (std::this_thread::get_id() != mine || worker != 0) inline_everywhere = false;
    });
  });
  for (const auto& v : visits) EXPECT_EQ(v.load(), 1);
  EXPECT_TRUE(inline_everywhere.load());
  // And after the outer loop, a loop spreads over the cores again.
  EXPECT_FALSE(inside_parallel_region());
}

}  // namespace
}  // namespace evar::imaging
