// Linear-time stable sort by a 64-bit key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>

#include "facerig/radix_sort.hpp"

namespace facerig {
namespace {

// Against std::stable_sort, on arrays above and below the size where the
// radix passes start, with full 64-bit keys, short keys (most digits shared,
// so passes are skipped) and many equal keys (the order of equals is kept).
TEST(RadixSort, MatchesStableSort) {
  std::mt19937_64 rng(3);
  for (size_t n : {size_t(0), size_t(1), size_t(500), size_t(5000), size_t(200000)})
    for (uint64_t mask : {~uint64_t(0), uint64_t(0xfff) << 40, uint64_t(7)}) {
      std::vector<std::pair<uint64_t, int>> items(n);
      for (size_t i = 0; i < n; ++i) items[i] = {rng() & mask, static_cast<int>(i)};
      auto want = items;
      std::stable_sort(want.begin(), want.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      radix_sort(items, [](const auto& x) { return x.first; });
      EXPECT_EQ(items, want) << n << " items, key mask " << std::hex << mask;
    }
}

}  // namespace
}  // namespace facerig
