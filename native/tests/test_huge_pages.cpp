// Large arrays on huge pages: the advice must never change what an array holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "facerig/huge_pages.hpp"

namespace facerig {
namespace {

TEST(HugePages, AssignHoldsTheValuesAtAnySize) {
  // Below the 4 MB where advice starts, and well above it (3 huge pages and
  // a part), into an empty vector, a smaller one and one already big enough.
  for (size_t n : {size_t(0), size_t(1), size_t(1000), size_t(3) << 20}) {
    std::vector<int32_t> empty, small(7, 5), big(n + 10, 9);
    for (auto* v : {&empty, &small, &big}) {
      assign_on_huge_pages(*v, n, int32_t(-3));
      ASSERT_EQ(v->size(), n);
      EXPECT_EQ(std::count(v->begin(), v->end(), -3), static_cast<long>(n));
    }
  }
}

TEST(HugePages, ZerosAreZeros) {
  const Points big = zeros_on_huge_pages<Points>(500000, 3);  // 12 MB
  EXPECT_EQ(big.rows(), 500000);
  EXPECT_EQ(big.cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd small = zeros_on_huge_pages<Eigen::VectorXd>(3, 1);
  EXPECT_EQ(small, Eigen::VectorXd::Zero(3));
}

TEST(HugePages, AdviceOnOddRangesIsHarmless) {
  // Unaligned, tiny, null and empty ranges: nothing to advise, nothing breaks.
  std::vector<char> bytes(size_t(9) << 20, 1);
  advise_huge_pages(bytes.data() + 1, bytes.size() - 3);
  advise_huge_pages(bytes.data(), 10);
  advise_huge_pages(nullptr, size_t(8) << 20);
  advise_huge_pages(bytes.data(), 0);
  EXPECT_EQ(std::count(bytes.begin(), bytes.end(), 1), static_cast<long>(bytes.size()));
}

}  // namespace
}  // namespace facerig
