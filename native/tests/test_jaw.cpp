// The jaw rotation of paper 3.3 on a ball standing in for a head, with a
// lower and an upper "tooth" as separate parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "facerig/frame.hpp"
#include "facerig/jaw.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

struct Scene {
  Mesh mesh;
  Topology topo;
  std::vector<char> skin;
  Landmarks l;
  HeadFrame f;  // left +X, up +Y, front +Z, width 16
  int lower_tooth_first = 0, upper_tooth_first = 0;
};

void set(Landmarks& l, Landmark k, const Vec3& p) {
  l[k].found = true;
  l[k].position = p;
}

Scene scene(bool hinges = true, bool ears = true) {
  Scene s;
  const Mesh head = icosphere(8.0, 4);
  const Mesh lower = icosphere(0.5, 1, Vec3(0, -4.0, 5.0));
  const Mesh upper = icosphere(0.5, 1, Vec3(0, -1.5, 5.5));
  s.lower_tooth_first = static_cast<int>(head.vertices.rows());
  s.upper_tooth_first = s.lower_tooth_first + static_cast<int>(lower.vertices.rows());
  s.mesh = combine(combine(head, lower), upper);
  s.topo = build_topology(s.mesh, 1e-9);
  s.skin = largest_part_mask(s.mesh, s.topo);
  s.f.width = 16;
  set(s.l, Landmark::mouth_corner_L, {2.5, -3.0, 7.0});
  set(s.l, Landmark::mouth_corner_R, {-2.5, -3.0, 7.0});
  set(s.l, Landmark::lip_upper_center, {0, -2.6, 7.5});
  set(s.l, Landmark::lip_lower_center, {0, -3.6, 7.2});
  if (ears) {
    set(s.l, Landmark::ear_root_L, {7.5, 0.5, -2.0});
    set(s.l, Landmark::ear_root_R, {-7.5, 0.5, -2.0});
  }
  if (hinges) {
    set(s.l, Landmark::jaw_hinge_L, {7.0, -1.0, -2.0});
    set(s.l, Landmark::jaw_hinge_R, {-7.0, -1.0, -2.0});
  }
  return s;
}

std::map<int, double> weight_of(const JawRig& jaw) {
  std::map<int, double> w;
  for (size_t i = 0; i < jaw.vertices.size(); ++i) w[jaw.vertices[i]] = jaw.weights[i];
  return w;
}

int nearest(const Mesh& m, const Vec3& p) {
  int best = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    if ((m.vertices.row(v).transpose() - p).squaredNorm() < (m.vertices.row(best).transpose() - p).squaredNorm())
      best = static_cast<int>(v);
  return best;
}

TEST(Jaw, WeightsGrowFromTheHingesAndStopAtTheCut) {
  const Scene s = scene();
  const JawRig jaw = build_jaw(s.mesh, s.topo, s.skin, s.l, s.f);
  EXPECT_TRUE(jaw.estimated.empty());
  EXPECT_TRUE(jaw.axis.isApprox(Vec3::UnitX()));
  const auto w = weight_of(jaw);
  for (double x : jaw.weights) {
    EXPECT_GT(x, 0.0);
    EXPECT_LE(x, 1.0);
  }
  // The crown, the forehead and the upper lip stay; the chin moves most.
  EXPECT_FALSE(w.count(nearest(s.mesh, {0, 8, 0})));
  EXPECT_FALSE(w.count(nearest(s.mesh, {0, 2, 7.7})));
  const int chin = nearest(s.mesh, {0, -6.5, 4.6});
  ASSERT_TRUE(w.count(chin));
  // Along the jaw line from the hinge forwards the weight rises.
  const int near_hinge = nearest(s.mesh, {6.8, -3.5, 0.5}), mid = nearest(s.mesh, {4.5, -5.0, 3.5});
  ASSERT_TRUE(w.count(near_hinge) && w.count(mid));
  EXPECT_LT(w.at(near_hinge), w.at(mid));
  EXPECT_LE(w.at(mid), w.at(chin) + 1e-12);
}

TEST(Jaw, BlendsAcrossTheCutAndTheNeckBelow) {
  const Scene s = scene();
  const JawRig jaw = build_jaw(s.mesh, s.topo, s.skin, s.l, s.f);
  const auto w = weight_of(jaw);
  // The mouth opens at the lip line: the cut blends over about an edge
  // there (fused lips stretch one row of triangles), and the neck under the
  // mandible fades out over a wide band (no fold under the chin).
  int in_between = 0;
  for (const auto& [v, x] : w) in_between += s.skin[v] && x > 0.05 && x < 0.95;
  EXPECT_GT(in_between, 0);
  const int throat = nearest(s.mesh, {0, -7.9, 1.0});
  EXPECT_LT(w.count(throat) ? w.at(throat) : 0.0, 0.5);
  const int chin = nearest(s.mesh, {0, -6.5, 4.6});
  EXPECT_GT(w.at(chin), 0.9);
}

TEST(Jaw, WeightsHaveNoSeamWhereTheNearerHingeChanges) {
  // The right hinge found far behind the left: the two hinges' ratios
  // differ where either hinge is the nearer, and taking the nearer one's
  // made a step there. Across that line the weight changes no faster than
  // beside it.
  Scene s = scene();
  const Vec3 left(7.0, -1.0, -2.0), right(-7.0, -1.0, -6.0);
  set(s.l, Landmark::jaw_hinge_R, right);
  const auto w = weight_of(build_jaw(s.mesh, s.topo, s.skin, s.l, s.f));
  auto nearer_left = [&](const Vec3& p) { return (p - left).norm() < (p - right).norm(); };
  double across = 0, beside = 0;
  for (const auto& [v, x] : w) {
    const Vec3 p = s.mesh.vertices.row(v).transpose();
    if (!s.skin[v] || p.y() > -4.5 || p.z() < 0) continue;  // the chin, below the cut's blend
    s.topo.for_each_neighbour(v, [&](int u) {
      const Vec3 q = s.mesh.vertices.row(u).transpose();
      const double rate = std::abs(x - (w.count(u) ? w.at(u) : 0.0)) / (q - p).norm();
      double& most = nearer_left(p) != nearer_left(q) ? across : beside;
      most = std::max(most, rate);
    });
  }
  ASSERT_GT(beside, 0);
  EXPECT_LT(across, 1.2 * beside);
}

TEST(Jaw, AWideOpeningDoesNotTurnTheSkinUnderTheChinOver) {
  // Opened wide, the jaw swings the chin's underside back into the throat: a
  // fade as narrow there as at the jaw's angles folds the skin between them
  // (47 triangles at 20 degrees here), the wider, lower one does not.
  Scene s = scene();
  // A neck: the ball below the mouth drawn out downwards.
  for (Eigen::Index v = 0; v < s.mesh.vertices.rows(); ++v)
    if (s.mesh.vertices(v, 1) < -3) s.mesh.vertices(v, 1) = -3 + 1.5 * (s.mesh.vertices(v, 1) + 3);
  JawOptions narrow;
  narrow.throat_band = narrow.neck_band;
  narrow.throat_drop = 0;
  narrow.unfold_rounds = 0;  // (evening out mends those too: the fade is what is tested)
  const double angle = 20 * M_PI / 180;
  EXPECT_GT(turned_over_count(s.mesh, pose_jaw(s.mesh.vertices, build_jaw(s.mesh, s.topo, s.skin, s.l, s.f, narrow), angle), &s.skin), 0);
  const JawRig jaw = build_jaw(s.mesh, s.topo, s.skin, s.l, s.f);
  EXPECT_EQ(turned_over_count(s.mesh, pose_jaw(s.mesh.vertices, jaw, angle), &s.skin), 0);
  // The chin's front still turns rigidly.
  EXPECT_GT(weight_of(jaw).at(nearest(s.mesh, {0, -6.5, 4.6})), 0.9);
}

// A shelf under the hinge axis (x), as the mouth's floor lies: opening
// moves it back as well as down, each vertex by its weight.
struct Shelf {
  static constexpr int n = 9;  // vertices a side
  Mesh mesh = flat_grid(n, 1.0);
  Topology topo;
  JawRig jaw;  // hinges on the x axis, no weights yet
  Shelf() {
    for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
      mesh.vertices.row(v) = Eigen::RowVector3d(mesh.vertices(v, 0), -1.0, 2.0 + 0.1 * mesh.vertices(v, 1));
    topo = build_topology(mesh, 1e-9);
    jaw.hinge_L = Vec3(1, 0, 0);
  }
  // The most triangles turned over opening by 0.1, 0.2 or 0.3.
  int folds() const {
    int most = 0;
    for (double a : {0.1, 0.2, 0.3}) most = std::max(most, turned_over_count(mesh, pose_jaw(mesh.vertices, jaw, a)));
    return most;
  }
};

TEST(Jaw, WhereTheTurnFoldsATriangleTheWeightsAreEvenedOutRoundIt) {
  // One vertex weighted well above its neighbours moves back past the row behind it.
  Shelf s;
  const int n = Shelf::n, spike = n * n / 2;
  for (int v = 0; v < n * n; ++v) {
    s.jaw.vertices.push_back(v);
    s.jaw.weights.push_back(v == spike ? 0.8 : 0.5);
  }
  ASSERT_GT(s.folds(), 0);
  EXPECT_EQ(even_out_jaw_folds(s.jaw, s.mesh, s.topo, 0.3, 3, 20), 0);
  EXPECT_EQ(s.folds(), 0);
  // Only the spike and the rings round it changed.
  const auto w = weight_of(s.jaw);
  ASSERT_EQ(w.size(), static_cast<size_t>(n * n));
  EXPECT_LT(w.at(spike), 0.8);
  EXPECT_EQ(w.at(0), 0.5);
  EXPECT_EQ(w.at(n * n - 1), 0.5);
}

TEST(Jaw, EvenedOutWeightsSpreadingOntoStillSkinAreTestedThere) {
  // One vertex weighted and the rest still: evened out, its weight spreads
  // to its neighbours, which then move triangles that nothing moved before;
  // the count returned must be what the weights now fold, those triangles
  // included (ICT 7000 with noise of 0.1 % of its size opened its mouth
  // over a triangle turned over so).
  Shelf s;
  s.jaw.vertices = {Shelf::n * Shelf::n / 2};
  s.jaw.weights = {0.8};
  ASSERT_GT(s.folds(), 0);
  const int left = even_out_jaw_folds(s.jaw, s.mesh, s.topo, 0.3, 3, 20);
  EXPECT_EQ(left, s.folds());  // (before they were: 0 returned, 6 folded)
  EXPECT_EQ(left, 0);
  EXPECT_GT(s.jaw.vertices.size(), 4u);
}

TEST(Jaw, LowerTeethFollowRigidlyUpperTeethStay) {
  const Scene s = scene();
  const auto w = weight_of(build_jaw(s.mesh, s.topo, s.skin, s.l, s.f));
  for (int v = s.lower_tooth_first; v < s.upper_tooth_first; ++v) EXPECT_EQ(w.count(v) ? w.at(v) : 0.0, 1.0) << v;
  for (int v = s.upper_tooth_first; v < s.mesh.vertices.rows(); ++v) EXPECT_FALSE(w.count(v)) << v;
}

TEST(Jaw, ALargePartAcrossTheCutIsCutLikeTheSkin) {
  // Gums and tongue in one piece, wider than the mouth, reaching from above
  // the slit to well below it: its lower part turns with the jaw, its top stays.
  Scene s = scene();
  const Mesh gums = icosphere(3.0, 2, Vec3(0, -3.0, 3.0));
  const int first = static_cast<int>(s.mesh.vertices.rows());
  s.mesh = combine(s.mesh, gums);
  s.topo = build_topology(s.mesh, 1e-9);
  s.skin = largest_part_mask(s.mesh, s.topo);
  const auto w = weight_of(build_jaw(s.mesh, s.topo, s.skin, s.l, s.f));
  Eigen::Index top = 0, bottom = 0;
  gums.vertices.col(1).maxCoeff(&top);
  gums.vertices.col(1).minCoeff(&bottom);
  top += first;
  bottom += first;
  EXPECT_FALSE(w.count(top));
  ASSERT_TRUE(w.count(bottom));
  EXPECT_EQ(w.at(bottom), 1.0);
}

TEST(Jaw, OpeningTurnsTheChinDownAndBackAboutTheHinges) {
  const Scene s = scene();
  const JawRig jaw = build_jaw(s.mesh, s.topo, s.skin, s.l, s.f);
  const double angle = 15 * M_PI / 180;
  const Points posed = pose_jaw(s.mesh.vertices, jaw, angle);
  const int chin = nearest(s.mesh, {0, -6.5, 4.6});
  const Vec3 before = s.mesh.vertices.row(chin).transpose(), after = posed.row(chin).transpose();
  EXPECT_LT(after.y(), before.y());
  EXPECT_LT(after.z(), before.z());
  // Turned by its weight times the angle about the hinge axis; distance to the axis kept.
  const auto w = weight_of(jaw);
  auto about_axis = [&](const Vec3& p) { Vec3 q = p - jaw.hinge_R; q.x() = 0; return q; };
  const Vec3 a = about_axis(before), b = about_axis(after);
  EXPECT_NEAR(a.norm(), b.norm(), 1e-9);
  EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())), w.at(chin) * angle, 1e-9);
  // What the jaw does not hold stays exactly.
  const int crown = nearest(s.mesh, {0, 8, 0});
  EXPECT_EQ(posed.row(crown), s.mesh.vertices.row(crown));
  EXPECT_TRUE(pose_jaw(s.mesh.vertices, jaw, 0.0).isApprox(s.mesh.vertices));
}

TEST(Jaw, MissingHingesAreEstimatedMissingMouthIsRefused) {
  const Scene from_ears = scene(false, true);
  const JawRig a = build_jaw(from_ears.mesh, from_ears.topo, from_ears.skin, from_ears.l, from_ears.f);
  ASSERT_EQ(a.estimated.size(), 2u);
  EXPECT_NE(a.estimated[0].find("below the ear root"), std::string::npos);
  EXPECT_FALSE(a.vertices.empty());
  const Scene bare = scene(false, false);
  const JawRig b = build_jaw(bare.mesh, bare.topo, bare.skin, bare.l, bare.f);
  EXPECT_NE(b.estimated[0].find("proportions"), std::string::npos);
  Scene no_mouth = scene();
  no_mouth.l[Landmark::mouth_corner_L].found = false;
  EXPECT_THROW(build_jaw(no_mouth.mesh, no_mouth.topo, no_mouth.skin, no_mouth.l, no_mouth.f), InputError);
}

}  // namespace
}  // namespace facerig::testing
