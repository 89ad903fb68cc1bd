// Telling noise from shape, and smoothing it away (denoise.hpp).
#include <gtest/gtest.h>


#include "facerig/denoise.hpp"
#include "facerig/geometry.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

double bending(const Mesh& m) {
  const Topology t = build_topology(m, default_weld_tolerance(m));
  return bending_correlation(m, t, compute_surface_fields(m, t).normals);
}

TEST(BendingCorrelation, IsHighOnSmoothSurfacesHoweverCoarseAndLowUnderNoise) {
  // (not an icosahedron of a few levels: all its variation is its twelve
  // five-valent vertices, each unlike its neighbours, which reads as noise)
  const Mesh fine = icosphere(1.0, 4), coarse = height_grid(8, 1.0, [](double x, double y) { return 0.3 * std::sin(2 * x + 1) * std::cos(2 * y); });
  const Mesh bumpy = height_grid(40, 1.0, [](double x, double y) { return 0.2 * std::sin(4 * x) * std::cos(3 * y); });
  for (const Mesh* m : {&fine, &coarse, &bumpy}) EXPECT_GT(bending(*m), 0.65);
  // noise of a fifth of the sphere's edge, of a twentieth of the grid's
  EXPECT_LT(bending(jittered(fine, 0.0045, 1)), 0.3);
  EXPECT_LT(bending(jittered(bumpy, 0.0009, 1)), 0.65);
  // noise on no vertex at all: nothing to tell
  EXPECT_EQ(bending(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}})), 1.0);
}

TEST(TaubinSmoothed, TakesTheNoiseOffASphereWithoutShrinkingIt) {
  const Mesh noisy = jittered(icosphere(1.0, 4), 0.0045, 2);  // a fifth of an edge
  const Topology t = build_topology(noisy, default_weld_tolerance(noisy));
  auto radii = [](const Points& x) { return x.rowwise().norm().eval(); };
  const Eigen::VectorXd before = radii(noisy.vertices), after = radii(taubin_smoothed(noisy, t, 10));
  auto spread = [](const Eigen::VectorXd& r) { return std::sqrt((r.array() - r.mean()).square().mean()); };
  EXPECT_LT(spread(after), 0.5 * spread(before));
  EXPECT_NEAR(after.mean(), 1.0, 0.01);
  EXPECT_TRUE(taubin_smoothed(noisy, t, 0).isApprox(noisy.vertices));
}

TEST(TaubinSmoothed, MovesCopiesOfAPositionAlike) {
  // two triangles sharing an edge, stored with that edge's vertices twice
  Mesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0.3}, {1, 0, 0}, {0, 1, 0.3}, {1, 1, 0}},
                     {{0, 1, 2}, {3, 5, 4}});
  const Topology t = build_topology(m, default_weld_tolerance(m));
  const Points x = taubin_smoothed(m, t, 3);
  EXPECT_EQ(x.row(1), x.row(3));
  EXPECT_EQ(x.row(2), x.row(4));
  EXPECT_FALSE(x.isApprox(m.vertices));
}

}  // namespace
}  // namespace facerig
