// Area-even surface samples and the depth-buffer visibility test.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "facerig/surface_samples.hpp"
#include "facerig/topology.hpp"
#include "facerig/visibility.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

TEST(SurfaceSamples, CountAndPlacement) {
  const Mesh m = icosphere(2.0, 3);
  const std::vector<char> all(m.vertices.rows(), 1);
  const std::vector<Vec3> s = sample_surface(m, all, 5000);
  // Systematic sampling: the count is the one asked for, give or take the
  // carry left at the end and rounding.
  EXPECT_NEAR(static_cast<double>(s.size()), 5000.0, 1.0);
  // Points lie on the triangles: between the inscribed polyhedron's face
  // distance and the sphere (edge 0.15 r -> sagitta < 0.5 % of r).
  for (const Vec3& p : s) {
    ASSERT_LE(p.norm(), 2.0 + 1e-9);
    ASSERT_GT(p.norm(), 2.0 * 0.99);
  }
  // Area-even: each octant holds about 1/8 of them (binomial sd ~ 1 %).
  int octant = 0;
  for (const Vec3& p : s) octant += p.x() > 0 && p.y() > 0 && p.z() > 0;
  EXPECT_NEAR(octant / double(s.size()), 0.125, 0.03);
  // Deterministic.
  EXPECT_EQ(sample_surface(m, all, 5000), s);
}

TEST(SurfaceSamples, FlippedFacesGiveThePointsTheyGiveUnflipped) {
  // Every third triangle wound the other way: with the topology's winding,
  // the very same points in the same order.
  const Mesh m = icosphere(2.0, 4);
  const std::vector<char> all(m.vertices.rows(), 1);
  Mesh r = m;
  for (Eigen::Index k = 0; k < m.triangles.rows(); k += 3) std::swap(r.triangles(k, 1), r.triangles(k, 2));
  const Topology topo = build_topology(r, default_weld_tolerance(r));
  EXPECT_EQ(sample_surface(r, all, 6000, &topo.winding), sample_surface(m, all, 6000));
  EXPECT_NE(sample_surface(r, all, 6000), sample_surface(m, all, 6000));  // without it they differ
}

TEST(SurfaceSamples, FineMeshesDoNotDependOnTheTrianglesOrder) {
  // Over 8 triangles a point: the walk follows a Morton curve, so the
  // triangles listed backwards give the same points, spread as evenly (each
  // octant about an eighth). 5120 triangles for 500 points, and 328k for
  // 12000 (the curve's keys then go through the radix sort).
  for (const auto& [levels, count] : {std::pair{4, 500}, std::pair{7, 12000}}) {
    const Mesh m = icosphere(2.0, levels);
    const std::vector<char> all(m.vertices.rows(), 1);
    Mesh r = m;
    for (Eigen::Index k = 0; k < m.triangles.rows(); ++k) r.triangles.row(k) = m.triangles.row(m.triangles.rows() - 1 - k);
    const std::vector<Vec3> s = sample_surface(m, all, count);
    EXPECT_EQ(sample_surface(r, all, count), s) << m.triangles.rows() << " triangles";
    EXPECT_NEAR(static_cast<double>(s.size()), count, 1.0);
    int octant = 0;
    for (const Vec3& p : s) octant += p.x() > 0 && p.y() > 0 && p.z() > 0;
    EXPECT_NEAR(octant / double(s.size()), 0.125, 0.03);
  }
}

TEST(SurfaceSamples, MaskSelectsTriangles) {
  const Mesh m = combine(icosphere(1.0, 2), icosphere(1.0, 2, Vec3(5, 0, 0)));
  std::vector<char> first(m.vertices.rows(), 0);
  for (Eigen::Index v = 0; v < 162; ++v) first[v] = 1;  // level 2: 162 vertices
  for (const Vec3& p : sample_surface(m, first, 1000)) ASSERT_LT(p.x(), 2.0);
  EXPECT_TRUE(sample_surface(m, std::vector<char>(m.vertices.rows(), 0), 1000).empty());
  EXPECT_TRUE(sample_surface(m, first, 0).empty());
}

TEST(Visibility, SphereSeesItsFrontHemisphere) {
  const double r = 1.0;
  const Mesh m = icosphere(r, 4);
  const double pixel = r / 100;
  const std::vector<char> seen = visible_along(m, Vec3::UnitZ(), Vec3::UnitY(), pixel, 2 * pixel);
  int front = 0, back = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    const double z = m.vertices(v, 2);
    // A vertex counts as seen when it lies within `tolerance` (2 pixels) of
    // the nearest surface in its cell; where the surface slopes by s (depth
    // per lateral distance) a cell spans up to s * sqrt(2) pixels of depth,
    // so only s < sqrt(2), i.e. z > r / sqrt(3) = 0.58 r, is guaranteed seen.
    // Behind the equator nothing may be.
    if (z > 0.65 * r) { EXPECT_TRUE(seen[v]) << v; ++front; }
    if (z < -0.1 * r) { EXPECT_FALSE(seen[v]) << v; ++back; }
  }
  EXPECT_GT(front, 400);  // 17.5 % of the sphere's area lies above z = 0.65 r
  EXPECT_GT(back, 1000);
}

TEST(Visibility, OccludersMaskLetsHiddenPartsShow) {
  // A small sphere behind a big one (along the view): hidden, unless only the
  // small sphere's own triangles occlude.
  const Mesh m = combine(icosphere(2.0, 3), icosphere(0.5, 3, Vec3(0, 0, -5)));
  const double pixel = 0.02;
  const std::vector<char> seen = visible_along(m, Vec3::UnitZ(), Vec3::UnitY(), pixel, 2 * pixel);
  const Eigen::Index big = 642;  // level 3 vertex count
  for (Eigen::Index v = big; v < m.vertices.rows(); ++v) EXPECT_FALSE(seen[v]) << v;
  std::vector<char> small_only(m.vertices.rows(), 0);
  for (Eigen::Index v = big; v < m.vertices.rows(); ++v) small_only[v] = 1;
  const std::vector<char> seen2 = visible_along(m, Vec3::UnitZ(), Vec3::UnitY(), pixel, 2 * pixel, &small_only);
  int small_front = 0;
  for (Eigen::Index v = big; v < m.vertices.rows(); ++v)
    if (m.vertices(v, 2) > -5 + 0.65 * 0.5) { EXPECT_TRUE(seen2[v]) << v; ++small_front; }  // as above
  EXPECT_GT(small_front, 80);
}

}  // namespace
}  // namespace facerig
