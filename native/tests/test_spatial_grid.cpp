// SpatialGrid queries against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "facerig/spatial_grid.hpp"

namespace facerig {
namespace {

std::vector<Vec3> random_points(int n, unsigned seed, const Vec3& extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(extent.x() * u(rng), extent.y() * u(rng), extent.z() * u(rng));
  return p;
}

int brute_nearest(const std::vector<Vec3>& p, const Vec3& q, double max_distance) {
  int best = -1;
  double d = max_distance;
  for (size_t i = 0; i < p.size(); ++i)
    if ((p[i] - q).norm() <= d) { d = (p[i] - q).norm(); best = static_cast<int>(i); }
  return best;
}

std::vector<int> brute_within(const std::vector<Vec3>& p, const Vec3& q, double r) {
  std::vector<int> out;
  for (size_t i = 0; i < p.size(); ++i)
    if ((p[i] - q).squaredNorm() <= r * r) out.push_back(static_cast<int>(i));
  return out;
}

struct GridCase {
  const char* name;
  double cell, radius;
};
void PrintTo(const GridCase& c, std::ostream* os) { *os << c.name << " (cell " << c.cell << ", radius " << c.radius << ")"; }

class SpatialGridVsBruteForce : public ::testing::TestWithParam<GridCase> {};

TEST_P(SpatialGridVsBruteForce, NearestAndWithin) {
  const GridCase c = GetParam();
  const Vec3 extent(2.0, 1.0, 0.5);
  const std::vector<Vec3> pts = random_points(3000, 5, extent);
  const SpatialGrid grid(pts, c.cell);
  ASSERT_EQ(grid.size(), pts.size());
  // Queries inside and around the box (outside it the cells are clamped).
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.3, 1.3);
  std::vector<int> got;
  for (int k = 0; k < 400; ++k) {
    const Vec3 q(extent.x() * u(rng), extent.y() * u(rng), extent.z() * u(rng));
    const int expected = brute_nearest(pts, q, c.radius);
    const int n = grid.nearest(q, c.radius);
    if (expected < 0) {
      EXPECT_EQ(n, -1) << "query " << k;
    } else {
      ASSERT_GE(n, 0) << "query " << k;
      // Same distance (ties between equidistant points are vanishingly rare here).
      EXPECT_DOUBLE_EQ((grid.point(n) - q).norm(), (pts[expected] - q).norm()) << "query " << k;
    }
    grid.within(q, c.radius, got);
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, brute_within(pts, q, c.radius)) << "query " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(CellSizes, SpatialGridVsBruteForce,
                         ::testing::Values(GridCase{"matched", 0.05, 0.05},     // cell = query scale
                                           GridCase{"fine_cells", 0.01, 0.08},  // query spans many cells
                                           GridCase{"coarse_cells", 0.5, 0.03},
                                           GridCase{"tiny_cell", 1e-9, 0.05},   // enlarged by the cell cap
                                           GridCase{"huge_radius", 0.05, 10.0}),  // radius covers everything
                         [](const ::testing::TestParamInfo<GridCase>& info) { return std::string(info.param.name); });

// However far the query lies, inside the grid or many grid sizes off it, and
// whatever the cell: the nearest of all points.
TEST(SpatialGrid, NearestAnywhere) {
  const Vec3 extent(2.0, 1.0, 0.5);
  const std::vector<Vec3> pts = random_points(2000, 6, extent);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double cell : {0.01, 0.1, 1.0})
    for (double spread : {0.5, 3.0, 100.0}) {
      const SpatialGrid grid(pts, cell);
      for (int k = 0; k < 100; ++k) {
        const Vec3 q = 0.5 * extent + spread * Vec3(u(rng), u(rng), u(rng));
        const int n = grid.nearest(q);
        ASSERT_GE(n, 0) << "cell " << cell << " spread " << spread << " query " << k;
        EXPECT_DOUBLE_EQ((grid.point(n) - q).norm(), (pts[brute_nearest(pts, q, 1e300)] - q).norm())
            << "cell " << cell << " spread " << spread << " query " << k;
      }
    }
  // One point, asked from far away.
  const SpatialGrid one({Vec3(1, 2, 3)}, 0.1);
  EXPECT_EQ(one.nearest(Vec3(1e6, -1e6, 0)), 0);
}

TEST(SpatialGrid, EmptyAndDegenerateSets) {
  const SpatialGrid empty({}, 0.1);
  EXPECT_EQ(empty.nearest(Vec3::Zero(), 1.0), -1);
  EXPECT_EQ(empty.nearest(Vec3::Zero()), -1);
  std::vector<int> out{7};
  empty.within(Vec3::Zero(), 1.0, out);
  EXPECT_TRUE(out.empty());
  // All points at one position (zero extent).
  const SpatialGrid same(std::vector<Vec3>(5, Vec3(1, 1, 1)), 0.1);
  EXPECT_GE(same.nearest(Vec3(1, 1, 1.05), 0.1), 0);
  EXPECT_EQ(same.nearest(Vec3(1, 1, 1.5), 0.1), -1);
  same.within(Vec3(1, 1, 1), 0.01, out);
  EXPECT_EQ(out.size(), 5u);
  // A flat set (zero extent along z), as a planar mesh gives.
  std::vector<Vec3> flat = random_points(500, 2, Vec3(1, 1, 0));
  const SpatialGrid g(flat, 0.05);
  for (const Vec3& q : {Vec3(0.5, 0.5, 0.0), Vec3(0.1, 0.9, 0.02)}) {
    const int n = g.nearest(q, 0.2);
    ASSERT_GE(n, 0);
    EXPECT_DOUBLE_EQ((g.point(n) - q).norm(), (flat[brute_nearest(flat, q, 0.2)] - q).norm());
  }
}

// Equidistant points go to the larger index, whichever cell each lies in
// and whichever the query reads first: the frame's mirror search depends on
// the answer not changing with the grid's cell size.
TEST(SpatialGrid, TiesGoToTheLargerIndex) {
  std::vector<Vec3> pts = random_points(200, 4, Vec3(1, 1, 1));
  const Vec3 q(0.5, 0.5, 0.5);
  // Four points at distance 0.01 from q, on both sides of cell borders.
  for (const Vec3& d : {Vec3(0.01, 0, 0), Vec3(-0.01, 0, 0), Vec3(0, 0.01, 0), Vec3(0, 0, -0.01)}) pts.push_back(q + d);
  for (double cell : {0.003, 0.01, 0.05, 0.5}) {
    const SpatialGrid grid(pts, cell);
    // The four are exactly equidistant only if rounding agrees; take the
    // brute-force answer with the same rule as the reference.
    int expected = -1;
    double best = 0.02 * 0.02;
    for (size_t i = 0; i < pts.size(); ++i) {
      const double d2 = (pts[i] - q).squaredNorm();
      if (d2 < best || (d2 == best && static_cast<int>(i) > expected)) { best = d2; expected = static_cast<int>(i); }
    }
    EXPECT_EQ(grid.nearest(q, 0.02), expected) << "cell " << cell;
  }
}

}  // namespace
}  // namespace facerig
