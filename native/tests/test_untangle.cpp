// untangle_triangles on grids folded by hand.
#include <gtest/gtest.h>

#include <random>

#include "facerig/untangle.hpp"

namespace facerig {
namespace {

// An n x n grid of unit squares in the plane z = 0, two triangles each.
struct Grid {
  Points rest;
  std::vector<Eigen::Vector3i> triangles;
  int n;
  int at(int i, int j) const { return j * (n + 1) + i; }
};

Grid grid(int n) {
  Grid g{Points((n + 1) * (n + 1), 3), {}, n};
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) g.rest.row(g.at(i, j)) << i, j, 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      g.triangles.emplace_back(g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1));
      g.triangles.emplace_back(g.at(i, j), g.at(i + 1, j + 1), g.at(i, j + 1));
    }
  return g;
}

// How many triangles face the other way at x than at rest (or lie flat).
int turned_over(const Grid& g, const Points& x) {
  int n = 0;
  for (const auto& t : g.triangles) {
    auto normal = [&](const Points& p) {
      return Vec3((p.row(t[1]) - p.row(t[0])).transpose().cross((p.row(t[2]) - p.row(t[0])).transpose()));
    };
    n += normal(g.rest).dot(normal(x)) <= 0;
  }
  return n;
}

const auto kFree = [](int, const Vec3& p) { return p; };

TEST(Untangle, MendsAVertexPushedPastItsNeighbours) {
  const Grid g = grid(4);
  Points x = g.rest;
  x.row(g.at(2, 2)) << 3.6, 2.7, 0.1;  // past (3, 2) and (3, 3)
  ASSERT_GT(turned_over(g, x), 0);
  std::vector<char> movable(static_cast<size_t>(x.rows()), 0);
  movable[g.at(2, 2)] = 1;  // only the pushed vertex may move back
  EXPECT_EQ(untangle_triangles(x, g.rest, g.triangles, movable, kFree), 0);
  EXPECT_EQ(turned_over(g, x), 0);
  for (int v = 0; v < x.rows(); ++v)
    if (v != g.at(2, 2)) EXPECT_EQ(x.row(v), g.rest.row(v)) << v;
}

TEST(Untangle, MendsARandomlyScrambledPatch) {
  const Grid g = grid(8);
  Points x = g.rest;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  std::vector<char> movable(static_cast<size_t>(x.rows()), 0);
  for (int j = 2; j <= 6; ++j)
    for (int i = 2; i <= 6; ++i) {
      x.row(g.at(i, j)) += Eigen::RowVector3d(u(rng), u(rng), 0.3 * u(rng));
      movable[g.at(i, j)] = 1;
    }
  ASSERT_GT(turned_over(g, x), 5);
  EXPECT_EQ(untangle_triangles(x, g.rest, g.triangles, movable, kFree), 0);
  EXPECT_EQ(turned_over(g, x), 0);
}

TEST(Untangle, KeepsToTheConstraintAndCountsWhatItCannotMend) {
  const Grid g = grid(2);
  Points x = g.rest;
  x.row(g.at(1, 1)) << 2.5, 1.0, 0.0;  // out past the grid's right edge
  std::vector<char> movable(static_cast<size_t>(x.rows()), 0);
  movable[g.at(1, 1)] = 1;
  // Held to x >= 2.2: the triangles on the right cannot face the right way again.
  const int left = untangle_triangles(x, g.rest, g.triangles, movable, [](int, const Vec3& p) {
    return Vec3(std::max(p.x(), 2.2), p.y(), p.z());
  });
  EXPECT_GT(left, 0);
  EXPECT_GE(x(g.at(1, 1), 0), 2.2);
  // Nothing movable: nothing moves, and the count says so.
  Points y = g.rest;
  y.row(g.at(1, 1)) << 2.5, 1.0, 0.0;
  const Points before = y;
  EXPECT_GT(untangle_triangles(y, g.rest, g.triangles, std::vector<char>(static_cast<size_t>(y.rows()), 0), kFree), 0);
  EXPECT_EQ(y, before);
}

TEST(Untangle, LeavesTrianglesDegenerateAtRestAlone) {
  Points rest(3, 3);
  rest << 0, 0, 0, 1, 0, 0, 2, 0, 0;  // on one line
  Points x = rest;
  x.row(1) << 1, -1, 0;
  const Points before = x;
  EXPECT_EQ(untangle_triangles(x, rest, {Eigen::Vector3i(0, 1, 2)}, {1, 1, 1}, kFree), 0);
  EXPECT_EQ(x, before);
}

}  // namespace
}  // namespace facerig
