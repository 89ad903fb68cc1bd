// Mirror plane of a bilaterally symmetric point set, in any pose.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "facerig/symmetry.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using facerig::testing::angle_degrees;

// A head-like blob symmetric only in x: an ellipsoid (axes 0.8, 1.0, 0.9)
// with a "nose" bump at +z, a "chin" bump low in front and a pair of "ears"
// at +-x. The bumps break the ellipsoid's y and z mirror planes, so x = 0 is
// the only plane. Half the points are made at x > 0 and mirrored, so the set
// is exactly symmetric.
std::vector<Vec3> symmetric_blob(int half_count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  auto bump = [](const Vec3& d, const Vec3& at, double height, double width) {
    return height * std::exp(-(d - at.normalized()).squaredNorm() / (width * width));
  };
  std::vector<Vec3> pts;
  while (static_cast<int>(pts.size()) < 2 * half_count) {
    Vec3 d(g(rng), g(rng), g(rng));
    d.normalize();
    d.x() = std::abs(d.x());
    const Vec3 e = d.cwiseProduct(Vec3(0.8, 1.0, 0.9));
    const double r = e.norm() + bump(d, Vec3(0, 0, 1), 0.25, 0.25) + bump(d, Vec3(0, -0.7, 0.7), 0.12, 0.3) +
                     bump(d, Vec3(1, 0.1, -0.1), 0.1, 0.2);
    const Vec3 p = r * d;
    pts.push_back(p);
    pts.emplace_back(-p.x(), p.y(), p.z());
  }
  return pts;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

TEST(MirrorPlane, AxisAlignedBlob) {
  const std::vector<Vec3> pts = symmetric_blob(3000, 1);
  const MirrorPlane m = find_mirror_plane(pts);
  EXPECT_NEAR(m.normal.norm(), 1.0, 1e-9);
  EXPECT_LT(std::min(angle_degrees(m.normal, Vec3::UnitX()), angle_degrees(-m.normal, Vec3::UnitX())), 1.0);
  EXPECT_NEAR(m.point.x(), 0.0, 0.01);
  // Exactly symmetric: mirrored samples land on samples (error ~0, well
  // under the 0.025 RMS-radius cap of the fine search).
  EXPECT_LT(m.error, 0.005);
}

TEST(MirrorPlane, RecoveredInAnyPose) {
  // Rotated by random rotations, scaled and moved: the plane's normal is the
  // rotated x axis within 1 degree (the ICP refinement converges to the
  // exact plane of an exactly symmetric set; 1 degree allows for sampling).
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> shift(-50.0, 50.0);
  const std::vector<Vec3> base = symmetric_blob(3000, 4);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3d R = random_rotation(rng);
    const double scale = std::pow(10.0, trial - 2);  // 0.01 .. 100
    const Vec3 t(shift(rng), shift(rng), shift(rng));
    std::vector<Vec3> pts;
    for (const Vec3& p : base) pts.push_back(scale * (R * p) + scale * t);
    const MirrorPlane m = find_mirror_plane(pts);
    const Vec3 truth = R * Vec3::UnitX();
    const double err = std::min(angle_degrees(m.normal, truth), angle_degrees(-m.normal, truth));
    EXPECT_LT(err, 1.0) << "trial " << trial << " scale " << scale;
    // The plane passes through the blob's mirror plane: the centre maps to itself.
    const Vec3 centre = scale * t;
    EXPECT_LT(std::abs((centre - m.point).dot(m.normal)), 0.01 * scale) << "trial " << trial;
  }
}

TEST(MirrorPlane, TooFewPointsGivesTheDefault) {
  const MirrorPlane m = find_mirror_plane({Vec3(0, 0, 0), Vec3(1, 0, 0)});
  EXPECT_NEAR(m.normal.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace facerig
