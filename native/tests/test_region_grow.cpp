// Ring-by-ring growth from a seed, checked against a brute-force BFS.
#include <gtest/gtest.h>

#include <algorithm>
#include <queue>
#include <set>

#include "facerig/region_grow.hpp"
#include "facerig/topology.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

// Graph distance (in edges) from seed over vertices within radius and allowed; -1 unreached.
std::vector<int> bfs(const Mesh& m, const Topology& t, int seed, double radius, const std::vector<char>* allowed) {
  std::vector<int> d(t.vertex_count(), -1);
  std::queue<int> q;
  d[seed] = 0;
  q.push(seed);
  while (!q.empty()) {
    const int v = q.front();
    q.pop();
    t.for_each_neighbour(v, [&](int j) {
      if (d[j] >= 0 || (vertex(m, j) - vertex(m, seed)).norm() > radius) return;
      if (allowed && !(*allowed)[j]) return;
      d[j] = d[v] + 1;
      q.push(j);
    });
  }
  return d;
}

void expect_matches_bfs(const Mesh& m, const Topology& t, int seed, double radius, const std::vector<char>* allowed) {
  const GrownRegion r = grow_region(m, t, seed, radius, allowed);
  const std::vector<int> d = bfs(m, t, seed, radius, allowed);
  ASSERT_EQ(r.vertices.size(), r.ring.size());
  ASSERT_FALSE(r.vertices.empty());
  EXPECT_EQ(r.vertices.front(), seed);
  EXPECT_EQ(r.ring.front(), 0);
  EXPECT_TRUE(std::is_sorted(r.ring.begin(), r.ring.end())) << "rings come out in order";
  std::set<int> seen;
  for (size_t k = 0; k < r.vertices.size(); ++k) {
    const int v = r.vertices[k];
    EXPECT_TRUE(seen.insert(v).second) << "vertex " << v << " reached twice";
    EXPECT_LE((vertex(m, v) - vertex(m, seed)).norm(), radius) << v;
    if (allowed && k > 0) EXPECT_TRUE((*allowed)[v]) << v;
    EXPECT_EQ(r.ring[k], d[v]) << "ring of " << v << " is its graph distance";
  }
  const auto reachable = std::count_if(d.begin(), d.end(), [](int x) { return x >= 0; });
  EXPECT_EQ(static_cast<long>(r.vertices.size()), reachable) << "every reachable vertex in the radius is reached";
}

TEST(RegionGrow, FromGridCentreReachesTheDisc) {
  const int n = 21;
  const Mesh m = flat_grid(n, 1.0);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  const int centre = n / 2 + n * (n / 2);
  const double radius = 0.55;
  expect_matches_bfs(m, t, centre, radius, nullptr);
  // On a convex disc every vertex within the radius is connected, so the
  // region is exactly the vertices within the radius.
  const GrownRegion r = grow_region(m, t, centre, radius);
  size_t inside = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) inside += (vertex(m, v) - vertex(m, centre)).norm() <= radius;
  EXPECT_EQ(r.vertices.size(), inside);
  // Rings grow outwards: ring 1 is the one-ring (6 neighbours on this grid).
  EXPECT_EQ(std::count(r.ring.begin(), r.ring.end(), 1), 6);
  EXPECT_GT(r.ring.back(), 3);
}

TEST(RegionGrow, RespectsTheAllowedMask) {
  const int n = 21;
  const Mesh m = flat_grid(n, 1.0);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  const int centre = n / 2 + n * (n / 2);
  // Only the right half (x >= 0) is allowed.
  std::vector<char> half(m.vertices.rows());
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) half[v] = m.vertices(v, 0) >= -1e-12;
  expect_matches_bfs(m, t, centre, 0.6, &half);
  // A wall (column x = 0.3 blocked) cuts off what lies beyond it even within the radius.
  std::vector<char> wall(m.vertices.rows(), 1);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    if (std::abs(m.vertices(v, 0) - 0.3) < 1e-9) wall[v] = 0;
  const GrownRegion r = grow_region(m, t, centre, 0.8, &wall);
  for (int v : r.vertices) EXPECT_LT(m.vertices(v, 0), 0.3) << v;
  expect_matches_bfs(m, t, centre, 0.8, &wall);
}

TEST(RegionGrow, StaysOnTheSeedsSheet) {
  // Two parallel sheets 0.1 apart: the other sheet lies within the radius
  // but is not connected, so it is never reached.
  const Mesh a = flat_grid(11, 1.0);
  const Mesh b = transformed(a, Eigen::Matrix3d::Identity(), 1.0, Vec3(0, 0, 0.1));
  const Mesh m = combine(a, b);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  const GrownRegion r = grow_region(m, t, 60, 0.5);
  ASSERT_GT(r.vertices.size(), 10u);
  for (int v : r.vertices) EXPECT_LT(v, a.vertices.rows());
}

TEST(RegionGrow, GrowthStopsAtTheRadiusEvenIfThePathReturns) {
  // A U-shaped strip: its two arms are close in space but far along the
  // surface; with a radius covering both arm tips but not the bend, growth
  // from one tip never reaches the other.
  std::vector<Vec3> v;
  std::vector<Eigen::Vector3i> f;
  // Path: up the left arm (x = 0), across the top (y = 2), down the right arm (x = 0.4).
  std::vector<Vec3> path;
  for (int k = 0; k <= 20; ++k) path.emplace_back(0, 0.1 * k, 0);
  for (int k = 1; k <= 4; ++k) path.emplace_back(0.1 * k, 2, 0);
  for (int k = 19; k >= 0; --k) path.emplace_back(0.4, 0.1 * k, 0);
  for (const Vec3& p : path) {
    v.push_back(p);
    v.push_back(p + Vec3(0, 0, 0.05));
  }
  for (int k = 0; k + 1 < static_cast<int>(path.size()); ++k) {
    f.push_back({2 * k, 2 * k + 2, 2 * k + 3});
    f.push_back({2 * k, 2 * k + 3, 2 * k + 1});
  }
  const Mesh m = make_mesh(v, f);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  const GrownRegion r = grow_region(m, t, 0, 0.6);
  for (int x : r.vertices) EXPECT_LT(m.vertices(x, 0), 0.2) << "reached the other arm at vertex " << x;
  expect_matches_bfs(m, t, 0, 0.6, nullptr);
}

TEST(RegionGrow, SeedOutOfRangeIsEmpty) {
  const Mesh m = flat_grid(5, 1.0);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  EXPECT_TRUE(grow_region(m, t, -1, 1.0).vertices.empty());
  EXPECT_TRUE(grow_region(m, t, 25, 1.0).vertices.empty());
  // Radius 0: the seed alone.
  const GrownRegion r = grow_region(m, t, 12, 0.0);
  EXPECT_EQ(r.vertices, std::vector<int>{12});
}

TEST(RegionGrow, SeedOnAWeldedCopyStartsAtItsRepresentative) {
  const Mesh m = cube(1.0, 2);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  int copy = -1;
  for (int v = 0; v < t.vertex_count(); ++v)
    if (t.representative[v] != v) { copy = v; break; }
  ASSERT_GE(copy, 0);
  const GrownRegion r = grow_region(m, t, copy, 0.5);
  ASSERT_FALSE(r.vertices.empty());
  EXPECT_EQ(r.vertices.front(), t.representative[copy]);
  for (int v : r.vertices) EXPECT_EQ(t.representative[v], v) << "only representatives are reported";
}

}  // namespace
}  // namespace facerig
