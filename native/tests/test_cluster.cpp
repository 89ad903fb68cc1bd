// Agglomerative clustering of candidate vertices (paper section 2.2).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "facerig/cluster.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

// Blob a: 30 points around (0, 0, 0); blob b: 20 points around (1, 0, 0);
// spread 0.02 (uniform in a cube), so the gap between blobs is ~0.96.
Points two_blobs(std::vector<int>& a, std::vector<int>& b) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  Points p(50, 3);
  for (int i = 0; i < 50; ++i) {
    const bool in_b = i % 5 == 1 || i % 5 == 3;  // interleaved indices: order must not matter
    p.row(i) << (in_b ? 1.0 : 0.0) + u(rng), u(rng), u(rng);
    (in_b ? b : a).push_back(i);
  }
  return p;
}

Vec3 mean_of(const Points& p, const std::vector<int>& idx) {
  Vec3 c = Vec3::Zero();
  for (int i : idx) c += p.row(i).transpose();
  return c / double(idx.size());
}

TEST(Cluster, TwoSeparatedBlobsLargestFirst) {
  std::vector<int> a, b;
  const Points p = two_blobs(a, b);
  std::vector<int> all(50);
  for (int i = 0; i < 50; ++i) all[i] = i;
  const auto clusters = cluster_candidates(p, all, 0.1);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].members, a);  // 30 members, sorted
  EXPECT_EQ(clusters[1].members, b);  // 20
  EXPECT_TRUE(clusters[0].centroid.isApprox(mean_of(p, a), 1e-12));
  EXPECT_TRUE(clusters[1].centroid.isApprox(mean_of(p, b), 1e-12));
  for (const Cluster& c : clusters) {
    // The member nearest the centroid, by brute force.
    int best = -1;
    for (int v : c.members)
      if (best < 0 || (p.row(v).transpose() - c.centroid).norm() < (p.row(best).transpose() - c.centroid).norm())
        best = v;
    EXPECT_EQ(member_nearest_centroid(p, c), best);
  }
}

TEST(Cluster, ThresholdAboveTheGapMergesEverything) {
  std::vector<int> a, b;
  const Points p = two_blobs(a, b);
  std::vector<int> all(50);
  for (int i = 0; i < 50; ++i) all[i] = i;
  const auto clusters = cluster_candidates(p, all, 1.5);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].members.size(), 50u);
  EXPECT_TRUE(clusters[0].centroid.isApprox(mean_of(p, all), 1e-12));
}

TEST(Cluster, OnlyTheCandidatesAreClustered) {
  std::vector<int> a, b;
  const Points p = two_blobs(a, b);
  // Only blob b's points: one cluster, and nothing from a.
  const auto clusters = cluster_candidates(p, b, 0.1);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].members, b);
}

TEST(Cluster, EmptyAndSingleInput) {
  Points p(1, 3);
  p << 1, 2, 3;
  EXPECT_TRUE(cluster_candidates(p, {}, 0.1).empty());
  const auto one = cluster_candidates(p, {0}, 0.1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].members, std::vector<int>{0});
  EXPECT_TRUE(one[0].centroid.isApprox(Vec3(1, 2, 3)));
  EXPECT_EQ(member_nearest_centroid(p, one[0]), 0);
  EXPECT_EQ(member_nearest_centroid(p, Cluster{}), -1);
}

TEST(Cluster, ChainsMergeThroughRecomputedCentroids) {
  // Points 0.08 apart on a line, threshold 0.1: neighbours merge, and the
  // merged centroids keep merging until the count stops changing, so a
  // chain collapses into one cluster; a point 1.0 beyond the end stays alone.
  Points p(12, 3);
  for (int i = 0; i < 11; ++i) p.row(i) << 0.08 * i, 0, 0;
  p.row(11) << 0.08 * 10 + 1.0, 0, 0;
  std::vector<int> all(12);
  for (int i = 0; i < 12; ++i) all[i] = i;
  const auto clusters = cluster_candidates(p, all, 0.1);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].members.size(), 11u);
  EXPECT_EQ(clusters[1].members, std::vector<int>{11});
}

TEST(Cluster, EqualSizesOrderedByFirstVertex) {
  Points p(4, 3);
  p << 5, 0, 0, 0, 0, 0, 5.01, 0, 0, 0.01, 0, 0;
  const auto clusters = cluster_candidates(p, {0, 1, 2, 3}, 0.1);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].members, (std::vector<int>{0, 2}));
  EXPECT_EQ(clusters[1].members, (std::vector<int>{1, 3}));
}

// Groups by brute force: a flood over every pair within the distance.
std::vector<int> brute_groups(const std::vector<Vec3>& p, double d) {
  std::vector<int> group(p.size(), -1);
  int count = 0;
  for (size_t s = 0; s < p.size(); ++s) {
    if (group[s] >= 0) continue;
    std::vector<size_t> stack{s};
    group[s] = count;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      for (size_t j = 0; j < p.size(); ++j)
        if (group[j] < 0 && (p[i] - p[j]).squaredNorm() <= d * d) {
          group[j] = count;
          stack.push_back(j);
        }
    }
    ++count;
  }
  return group;
}

TEST(Cluster, LinkWithinMatchesBruteForceAtEveryDensity) {
  // Clumps (dense: many points a cell) and scattered points (a cell each),
  // with distances from far below to above the spacing, so chains, cells
  // joined through their corners and cells left apart all occur.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> p;
  for (int c = 0; c < 6; ++c) {
    const Vec3 centre(u(rng), u(rng), u(rng));
    for (int k = 0; k < 120; ++k) p.push_back(centre + 0.05 * Vec3(u(rng), u(rng), u(rng)));
  }
  for (int k = 0; k < 300; ++k) p.push_back(Vec3(u(rng), u(rng), u(rng)));
  for (double d : {0.005, 0.02, 0.05, 0.1, 0.2, 0.4, 3.0}) {
    const std::vector<int> got = link_within(p, d), want = brute_groups(p, d);
    EXPECT_EQ(got, want) << "distance " << d;
  }
  EXPECT_TRUE(link_within({}, 0.1).empty());
  EXPECT_EQ(link_within({Vec3(1, 2, 3)}, 0.1), std::vector<int>{0});
}

}  // namespace
}  // namespace facerig
