// The surface's normal at a scale: smooth over jitter, still the surface's.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "facerig/geometry.hpp"
#include "facerig/normals_at_scale.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

template <class Normals>
double worst_tilt_degrees(const Normals& normal, const std::vector<char>& where, const Vec3& truth) {
  double worst = 0;
  for (size_t v = 0; v < where.size(); ++v)
    if (where[v]) worst = std::max(worst, angle_degrees(normal(static_cast<int>(v)), truth));
  return worst;
}

TEST(NormalsAtScale, SmoothAJitteredPlaneIntoItsOwnNormal) {
  // 41 x 41 over [-1, 1]^2: edges 0.05, jitter 0.3 % of the diagonal.
  const Mesh plane = jittered(flat_grid(41, 1.0), 0.003, 7);
  const Topology topo = build_topology(plane, default_weld_tolerance(plane));
  const std::vector<char> all(static_cast<size_t>(plane.vertices.rows()), 1);
  std::vector<char> inner(all.size(), 0);  // away from the rim, where the disc is whole
  for (Eigen::Index v = 0; v < plane.vertices.rows(); ++v)
    inner[v] = plane.vertices.row(v).head<2>().lpNorm<Eigen::Infinity>() < 0.7;
  const Points own = vertex_normals(plane, topo);
  const NormalsAtScale smooth(plane, topo, all, 0.25);
  ASSERT_GT(worst_tilt_degrees([&](int v) { return Vec3(own.row(v).transpose()); }, inner, Vec3::UnitZ()), 10.0);
  EXPECT_LT(worst_tilt_degrees(smooth, inner, Vec3::UnitZ()), 3.0);
  // and from vertex to vertex they turn little
  for (Eigen::Index v = 0; v + 1 < plane.vertices.rows(); ++v)
    if (inner[v] && inner[v + 1]) EXPECT_LT(angle_degrees(smooth(int(v)), smooth(int(v + 1))), 2.0) << v;
}

TEST(NormalsAtScale, FollowACurveLargerThanTheirScale) {
  const Mesh ball = icosphere(1.0, 4);
  const Topology topo = build_topology(ball, default_weld_tolerance(ball));
  const std::vector<char> all(static_cast<size_t>(ball.vertices.rows()), 1);
  const NormalsAtScale n(ball, topo, all, 0.15);
  for (Eigen::Index v = 0; v < ball.vertices.rows(); ++v)
    EXPECT_LT(angle_degrees(n(int(v)), ball.vertices.row(v).transpose()), 1.0) << v;
}

TEST(NormalsAtScale, AverageOnlyOverTheGivenVertices) {
  // Two sheets facing opposite ways, 0.1 apart: over the upper one alone
  // the lower one's normals do not cancel it.
  const Mesh up = flat_grid(11, 1.0);
  Mesh down = transformed(up, Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix());
  down.vertices.col(2).array() -= 0.1;
  const Mesh both = combine(up, down);
  const Topology topo = build_topology(both, default_weld_tolerance(both));
  std::vector<char> upper(static_cast<size_t>(both.vertices.rows()), 0);
  for (Eigen::Index v = 0; v < up.vertices.rows(); ++v) upper[v] = 1;
  const NormalsAtScale n(both, topo, upper, 0.5);
  EXPECT_LT(worst_tilt_degrees(n, upper, Vec3::UnitZ()), 1e-6);
}

TEST(NormalsAtScale, OfASingleTriangleWhateverTheRadius) {
  // (fuzz_rig: one triangle and a tiny radius kept widening the lattice's
  // step, never reaching fewer nodes than the smallest lattice has)
  const Mesh one = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const Topology topo = build_topology(one, 1e-9);
  const std::vector<char> all(3, 1);
  for (double radius : {1.0, 1e9}) {
    const NormalsAtScale n(one, topo, all, radius);
    EXPECT_TRUE(n(0).isApprox(Vec3::UnitZ(), 1e-12)) << radius;
  }
  // a corner far beyond the radius from the triangle's centre has none
  EXPECT_EQ(NormalsAtScale(one, topo, all, 1e-9)(0), Vec3::Zero());
  // nor has a mesh whose extent overflows
  const Mesh vast = make_mesh({{-1e308, 0, 0}, {-0.9e308, 0, 0}, {-1e308, 1e307, 0},  //
                               {1e308, 0, 0}, {0.9e308, 0, 0}, {1e308, 1e307, 0}},
                              {{0, 1, 2}, {3, 5, 4}});
  const Topology vast_topo = build_topology(vast, 0.0);
  const NormalsAtScale none(vast, vast_topo, std::vector<char>(6, 1), 1.0);
  for (int v = 0; v < 6; ++v) EXPECT_EQ(none(v), Vec3::Zero()) << v;
}

TEST(NormalsAtScale, RefuseAMaskOfTheWrongSizeAndNoRadius) {
  const Mesh plane = flat_grid(3, 1.0);
  const Topology topo = build_topology(plane, default_weld_tolerance(plane));
  const std::vector<char> all(9, 1), short_mask(8, 1);
  EXPECT_THROW(NormalsAtScale(plane, topo, short_mask, 0.5), InputError);
  EXPECT_THROW(NormalsAtScale(plane, topo, all, 0.0), InputError);
}

}  // namespace
}  // namespace facerig
