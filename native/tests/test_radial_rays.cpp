// Rays from one point out through triangles: the farthest crossing.
#include <gtest/gtest.h>

#include "facerig/radial_rays.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

std::vector<Eigen::Vector3i> rows(const Triangles& t, Eigen::Index offset = 0) {
  std::vector<Eigen::Vector3i> out;
  for (Eigen::Index i = 0; i < t.rows(); ++i) out.emplace_back(t.row(i).transpose() + Eigen::Vector3i::Constant(offset));
  return out;
}

TEST(RadialRays, RaysInOnePlaneBesideTheOriginEachMeetAPlane) {
  // A fan of rays all to one side of the origin (a profile beside the
  // midline): their box is a rounding error wide, and the bin of a
  // triangle's far edge once overflowed into the first bin, so most rays
  // met nothing (2 of 21).
  Mesh plane = flat_grid(20, 1.0);
  plane.vertices.col(2).setConstant(1.0);
  for (double side : {0.0, 0.013, -0.3}) {
    SCOPED_TRACE(side);
    std::vector<Vec3> directions;
    for (int i = 0; i <= 20; ++i) directions.push_back(Vec3(side, -0.5 + 0.05 * i, 1).normalized());
    const RadialRays rays(Vec3::Zero(), Vec3::UnitY(), Vec3::UnitZ(), plane.vertices, rows(plane.triangles), directions);
    for (const Vec3& u : directions) {
      const auto hit = rays.outermost(u);
      ASSERT_TRUE(hit) << u.transpose();
      EXPECT_NEAR(hit->distance * u.z(), 1.0, 1e-12);
    }
  }
}

TEST(RadialRays, EveryRayForwardsLeavesASphereAtItsChordsAndTheOuterOfTwo) {
  const Vec3 c(1, -2, 3);
  const Mesh inner = icosphere(1.0, 3, c), outer = icosphere(2.0, 2, c);
  Points x(inner.vertices.rows() + outer.vertices.rows(), 3);
  x << inner.vertices, outer.vertices;
  std::vector<Eigen::Vector3i> tris = rows(inner.triangles), more = rows(outer.triangles, inner.vertices.rows());
  std::vector<Vec3> directions;  // (forwards, out to 70 degrees off it)
  for (double a = -2.7; a <= 2.7; a += 0.3)
    for (double b = -2.7; b <= 2.7; b += 0.3) directions.push_back(Vec3(a, b, 1.0).normalized());
  const RadialRays one(c, Vec3::UnitX(), Vec3::UnitZ(), x, tris, directions);
  tris.insert(tris.end(), more.begin(), more.end());
  const RadialRays both(c, Vec3::UnitX(), Vec3::UnitZ(), x, tris, directions);
  int rays = 0;
  for (const Vec3& u : directions) {
    const auto hit = one.outermost(u), far = both.outermost(u);
    ASSERT_TRUE(hit && far) << u.transpose();
    // (a chord of the level-3 sphere lies at least 0.99 of its radius out)
    EXPECT_LE(hit->distance, 1.0 + 1e-12);
    EXPECT_GE(hit->distance, 0.99);
    EXPECT_GT(far->distance, 1.9);
    EXPECT_GE(far->triangle, static_cast<size_t>(inner.triangles.rows()));
    ++rays;
  }
  EXPECT_EQ(rays, 361);
}

TEST(RadialRays, ARayThroughAHoleOrAwayFromEveryTriangleCrossesNone) {
  const Mesh s = icosphere(1.0, 2);
  std::vector<Eigen::Vector3i> tris;
  const Vec3 hole = Vec3(0.3, 0.2, 1).normalized();
  for (const Eigen::Vector3i& t : rows(s.triangles)) {
    const Vec3 mid = (s.vertices.row(t[0]) + s.vertices.row(t[1]) + s.vertices.row(t[2])).transpose().normalized();
    if (mid.dot(hole) < 0.9 && mid.z() > 0) tris.push_back(t);  // (the front half, less a cap round `hole`)
  }
  const Vec3 elsewhere = Vec3(-0.5, -0.2, 1).normalized(), behind = Vec3(0, 0.3, -1).normalized();
  const RadialRays rays(Vec3::Zero(), Vec3::UnitY(), Vec3::UnitZ(), s.vertices, tris, {hole, elsewhere, behind});
  EXPECT_FALSE(rays.outermost(hole));
  EXPECT_FALSE(rays.outermost(behind));  // (no ray backwards)
  EXPECT_TRUE(rays.outermost(elsewhere));
}

}  // namespace
}  // namespace facerig::testing
