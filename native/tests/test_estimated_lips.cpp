// The lips' centres estimated from the mouth's profile on the midline.
#include <gtest/gtest.h>

#include <cmath>

#include "facerig/estimated_lips.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

constexpr double kW = 16;          // the frame's head width
constexpr double kMouthY = -3.5;   // the corners' height

// Height (z) of a mouth across the grid, by u = (y - kMouthY) / W: the upper
// lip's crest at u = 0.02, the lower's at -0.025, a sharp slit at 0.
double lips(double y) {
  const double u = (y - kMouthY) / kW;
  auto bump = [&](double at, double width) { return std::exp(-std::pow((u - at) / width, 2)); };
  return kW * (0.06 * bump(0.02, 0.012) + 0.06 * bump(-0.025, 0.015) - 0.03 * bump(0, 0.003));
}

struct Mouth {
  Mesh mesh;
  std::vector<char> skin;
  HeadFrame frame;
  Landmarks l;
};

// The grid round the mouth (y from kMouthY - 2 to + 2), the corners on it;
// `open`: the triangles within that many W of the slit taken out.
Mouth mouth(bool flat = false, double open = 0) {
  Mouth m;
  Mesh grid = height_grid(201, 2.0, [&](double, double y) { return flat ? 0.0 : lips(y + kMouthY); });
  grid.vertices.col(1).array() += kMouthY;
  std::vector<Eigen::Vector3i> kept;
  for (Eigen::Index t = 0; t < grid.triangles.rows(); ++t) {
    const Eigen::Vector3i c = grid.triangles.row(t).transpose();
    double y = 0;
    for (int k = 0; k < 3; ++k) y += grid.vertices(c[k], 1) / 3;
    if (std::abs(y - kMouthY) >= open * kW) kept.push_back(c);
  }
  std::vector<Vec3> v;
  for (Eigen::Index i = 0; i < grid.vertices.rows(); ++i) v.emplace_back(grid.vertices.row(i).transpose());
  m.mesh = make_mesh(v, kept);
  m.skin.assign(v.size(), 1);
  m.frame.width = kW;
  for (int s : {1, -1}) {
    LandmarkPoint& p = m.l[s > 0 ? Landmark::mouth_corner_L : Landmark::mouth_corner_R];
    p.found = true;
    p.position = Vec3(s * 1.2, kMouthY, flat ? 0.0 : lips(kMouthY));
  }
  return m;
}

void expect_at(const Landmarks& out, Landmark k, double u) {
  SCOPED_TRACE(landmark_name(k));
  ASSERT_TRUE(out[k].found);
  EXPECT_EQ(out[k].reason, "estimated");
  const Vec3 p = out[k].position;
  EXPECT_NEAR((p.y() - kMouthY) / kW, u, 0.003);        // (a ray every 0.0025 W)
  EXPECT_NEAR(p.z(), lips(p.y()), 1e-3 * kW);            // on the skin
  EXPECT_NEAR(p.x(), 0, 0.005 * kW);                     // on the midline, give or take
}

TEST(EstimatedLips, TheCentresLieJustBeyondTheCrestsEitherSideOfTheSlit) {
  for (double open : {0.0, 0.004}) {  // lips closed, and parted
    SCOPED_TRACE(open);
    const Mouth m = mouth(false, open);
    std::vector<std::string> notes;
    const Landmarks out = with_estimated_lips(m.mesh, m.skin, m.l, m.frame, notes);
    expect_at(out, Landmark::lip_upper_center, 0.02 + 0.006);
    expect_at(out, Landmark::lip_lower_center, -0.025 - 0.016);
    EXPECT_EQ(notes.size(), 2u);
  }
}

TEST(EstimatedLips, FoundOnesAreKeptAndNoCreaseEstimatesNothing) {
  Mouth m = mouth();
  m.l[Landmark::lip_upper_center].found = true;
  m.l[Landmark::lip_upper_center].position = Vec3(0, -3, 1);
  std::vector<std::string> notes;
  const Landmarks out = with_estimated_lips(m.mesh, m.skin, m.l, m.frame, notes);
  EXPECT_EQ(out[Landmark::lip_upper_center].position, Vec3(0, -3, 1));
  expect_at(out, Landmark::lip_lower_center, -0.025 - 0.016);
  ASSERT_EQ(notes.size(), 1u);
  // A plane has no slit: the lips stay missing (the muscles' placement
  // estimates them from the corners then).
  const Mouth flat = mouth(true);
  notes.clear();
  const Landmarks none = with_estimated_lips(flat.mesh, flat.skin, flat.l, flat.frame, notes);
  EXPECT_FALSE(none[Landmark::lip_upper_center].found);
  EXPECT_FALSE(none[Landmark::lip_lower_center].found);
  EXPECT_TRUE(notes.empty());
}

}  // namespace
}  // namespace facerig::testing
