// unfold_field: a muscle's field that would turn triangles over is eased
// until none does, and nothing it did not reach starts to move.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "facerig/unfold_field.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {
using namespace testing;

// The triangles of `mesh` that rest + the fields' sum turns over, each
// field times its contraction (1 when none are given).
int folds(const Mesh& mesh, const std::vector<const MuscleField*>& fields, const std::vector<double>& contractions = {}) {
  Points x = mesh.vertices;
  for (size_t m = 0; m < fields.size(); ++m)
    for (size_t i = 0; i < fields[m]->vertices.size(); ++i)
      x.row(fields[m]->vertices[i]) += (contractions.empty() ? 1.0 : contractions[m]) * fields[m]->displacement[i].transpose();
  return turned_over_count(mesh, x);
}

int folds(const Mesh& mesh, const MuscleField& f) { return folds(mesh, std::vector<const MuscleField*>{&f}); }

// Every vertex of the grid within `radius` of the centre, displaced by `at`.
template <class F>
MuscleField field_on(const Mesh& mesh, double radius, F&& at) {
  MuscleField f;
  f.name = "test";
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    const Vec3 p = mesh.vertices.row(v).transpose();
    if (p.norm() < radius) {
      f.vertices.push_back(static_cast<int>(v));
      f.displacement.push_back(at(p));
    }
  }
  return f;
}

TEST(UnfoldField, LeavesAFieldThatFoldsNothingAsItIs) {
  const Mesh grid = flat_grid(21, 1.0);  // edges 0.1
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField f = field_on(grid, 0.5, [](const Vec3& p) { return Vec3(0.3 * (0.5 - p.norm()), 0, 0); });
  const MuscleField before = f;
  ASSERT_EQ(folds(grid, f), 0);
  EXPECT_EQ(unfold_field(f, grid, topo, 30), 0);
  for (size_t i = 0; i < f.vertices.size(); ++i) EXPECT_EQ(f.displacement[i], before.displacement[i]);
}

TEST(UnfoldField, EvensOutASpikeThatFolds) {
  // One vertex pulled 1.5 edges sideways: over its neighbour, as a narrow
  // cone does on a coarse mesh.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField f = field_on(grid, 0.25, [](const Vec3& p) { return p.norm() < 1e-9 ? Vec3(0.15, 0, 0) : Vec3(0.01, 0, 0); });
  ASSERT_GT(folds(grid, f), 0);
  const std::vector<int> reached = f.vertices;
  EXPECT_EQ(unfold_field(f, grid, topo, 30), 0);
  EXPECT_EQ(folds(grid, f), 0);
  EXPECT_EQ(f.vertices, reached);  // nothing new moves
  // The pull is eased, not dropped: the centre still moves the most.
  double most = 0;
  for (size_t i = 0; i < f.vertices.size(); ++i) most = std::max(most, f.displacement[i].norm());
  EXPECT_GT(most, 0.02);
}

TEST(UnfoldField, DampsAnEvenCompressionPastZero) {
  // u = -1.5 x along x: every triangle inside turns over, and averaging
  // alone cannot change a field that changes at an even rate.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField f = field_on(grid, 0.6, [](const Vec3& p) { return Vec3(-1.5 * p.x(), 0, 0); });
  ASSERT_GT(folds(grid, f), 50);
  EXPECT_EQ(unfold_field(f, grid, topo, 30), 0);
  EXPECT_EQ(folds(grid, f), 0);
}

TEST(UnfoldField, DampsASliverAtTheFieldsEdgeToNothing) {
  // A sliver (its height 0.4 % of its length) with one corner just inside
  // the field and two outside, as noise leaves at a field's rim: the field
  // pushes that corner across. Evened out and damped at a constant rate,
  // the corner settles at a share of its neighbours' mean, which still
  // turns it over; damped harder round by round, it does not.
  Mesh grid = flat_grid(21, 1.0);
  const double radius = 0.45;
  auto inside = [&](Eigen::Index v) { return grid.vertices.row(v).norm() < radius; };
  Eigen::Index sliver = -1;  // of those with one corner inside, the one whose corner is deepest
  int corner = -1;
  double deepest = radius;
  for (Eigen::Index t = 0; t < grid.triangles.rows(); ++t) {
    int in = 0, k_in = -1;
    for (int k = 0; k < 3; ++k)
      if (inside(grid.triangles(t, k))) ++in, k_in = k;
    if (in == 1 && grid.vertices.row(grid.triangles(t, k_in)).norm() < deepest)
      sliver = t, corner = k_in, deepest = grid.vertices.row(grid.triangles(t, k_in)).norm();
  }
  ASSERT_GE(sliver, 0);
  const int c = grid.triangles(sliver, corner), a = grid.triangles(sliver, (corner + 1) % 3),
            b = grid.triangles(sliver, (corner + 2) % 3);
  const Vec3 pa = grid.vertices.row(a).transpose(), pb = grid.vertices.row(b).transpose();
  // Outwards from the centre, fading to nothing at the rim (the field as
  // the grid was; then the corner goes almost onto the opposite edge).
  MuscleField f = field_on(grid, radius, [&](const Vec3& p) { return Vec3(0.05 * (1 - p.norm() / radius) * p.normalized()); });
  const Vec3 mid = 0.5 * (pa + pb), away = (grid.vertices.row(c).transpose() - mid).normalized();
  grid.vertices.row(c) = (mid + 0.004 * (pb - pa).norm() * away).transpose();
  const Topology topo = build_topology(grid, 1e-9);
  ASSERT_GT(folds(grid, f), 0);
  EXPECT_EQ(unfold_field(f, grid, topo, 30), 0);
  EXPECT_EQ(folds(grid, f), 0);
}

TEST(UnfoldField, ASliversApexFollowsItsLongSideAndTheRestKeepsItsPull) {
  // A sliver b c a (a 2 % of b-c above it) on a triangle b d c: b and c rise
  // by 1, a by 0.2, and a crosses b-c. Evening the corners out would lower
  // b and c (a mouth corner's pull, on a decimated head); a follows instead.
  const Mesh m = make_mesh({{0, 0, 0}, {10, 0, 0}, {5, 0.2, 0}, {5, -3, 0}}, {{0, 1, 2}, {0, 3, 1}});
  const Topology topo = build_topology(m, 1e-9);
  MuscleField f;
  f.name = "test";
  f.vertices = {0, 1, 2};
  f.displacement = {Vec3(0, 1, 0), Vec3(0, 1, 0), Vec3(0, 0.2, 0)};
  ASSERT_EQ(folds(m, f), 1);
  EXPECT_EQ(unfold_field(f, m, topo, 30), 0);
  EXPECT_EQ(folds(m, f), 0);
  EXPECT_EQ(f.displacement[0], Vec3(0, 1, 0));
  EXPECT_EQ(f.displacement[1], Vec3(0, 1, 0));
  EXPECT_TRUE(f.displacement[2].isApprox(Vec3(0, 1, 0), 1e-12));
}

TEST(UnfoldField, CopiesOfAVertexMoveAlike) {
  // A square fan round a centre vertex that a UV seam splits into two copies.
  const Mesh fan = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 0}},
                             {{0, 1, 2}, {0, 2, 3}, {5, 3, 4}, {5, 4, 1}});
  const Topology topo = build_topology(fan, 1e-9);
  ASSERT_EQ(topo.representative[5], topo.representative[0]);
  MuscleField f;
  f.vertices = {0, 5};
  f.displacement = {Vec3(1.5, 0, 0), Vec3(1.5, 0, 0)};  // past the corner at x = 1
  ASSERT_GT(folds(fan, f), 0);
  EXPECT_EQ(unfold_field(f, fan, topo, 30), 0);
  EXPECT_EQ(folds(fan, f), 0);
  EXPECT_EQ(f.displacement[0], f.displacement[1]);
}

TEST(UnfoldField, MendsTwoFieldsThatFoldOnlyTogether) {
  // Each compresses x by 0.7 (no fold alone); together by 1.4, past zero.
  // The right one reaches a little further than the left.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField a = field_on(grid, 0.5, [](const Vec3& p) { return Vec3(-0.7 * p.x(), 0, 0); });
  MuscleField b = field_on(grid, 0.6, [](const Vec3& p) { return Vec3(-0.7 * p.x(), 0, 0); });
  ASSERT_EQ(folds(grid, a), 0);
  ASSERT_EQ(folds(grid, b), 0);
  ASSERT_GT(folds(grid, {&a, &b}), 20);
  const std::vector<int> reached_a = a.vertices, reached_b = b.vertices;
  EXPECT_EQ(unfold_fields({&a, &b}, grid, topo, 30), 0);
  EXPECT_EQ(folds(grid, {&a, &b}), 0);
  EXPECT_EQ(folds(grid, a), 0);
  EXPECT_EQ(folds(grid, b), 0);
  EXPECT_EQ(a.vertices, reached_a);  // neither spreads
  EXPECT_EQ(b.vertices, reached_b);
}

TEST(UnfoldField, EasesOnlyTheFieldsNotHeld) {
  // As above, with the first field held: the second alone gives way.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField a = field_on(grid, 0.5, [](const Vec3& p) { return Vec3(-0.7 * p.x(), 0, 0); });
  MuscleField b = field_on(grid, 0.6, [](const Vec3& p) { return Vec3(-0.7 * p.x(), 0, 0); });
  const MuscleField a_before = a, b_before = b;
  EXPECT_EQ(unfold_fields({&a, &b}, grid, topo, 30, 1), 0);
  EXPECT_EQ(folds(grid, {&a, &b}), 0);
  EXPECT_EQ(a.displacement, a_before.displacement);
  EXPECT_NE(b.displacement, b_before.displacement);
}

TEST(UnfoldField, WeighsEachFieldByItsContraction) {
  // As above: with the second at a quarter the pair compresses x by 0.875
  // and folds nothing, so nothing changes; at a half, by 1.05, and the
  // second gives way until that sum folds nothing.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField a = field_on(grid, 0.5, [](const Vec3& p) { return Vec3(-0.7 * p.x(), 0, 0); });
  MuscleField b = field_on(grid, 0.6, [](const Vec3& p) { return Vec3(-0.7 * p.x(), 0, 0); });
  const MuscleField a_before = a, b_before = b;
  ASSERT_EQ(folds(grid, {&a, &b}, {1.0, 0.25}), 0);
  EXPECT_EQ(unfold_fields({&a, &b}, {1.0, 0.25}, grid, topo, 30, 1), 0);
  EXPECT_EQ(b.displacement, b_before.displacement);
  ASSERT_GT(folds(grid, {&a, &b}, {1.0, 0.5}), 20);
  EXPECT_EQ(unfold_fields({&a, &b}, {1.0, 0.5}, grid, topo, 30, 1), 0);
  EXPECT_EQ(folds(grid, {&a, &b}, {1.0, 0.5}), 0);
  EXPECT_EQ(a.displacement, a_before.displacement);
  EXPECT_NE(b.displacement, b_before.displacement);
  // (eased for the half, not for full strength: the pair at 1 + 1 still folds)
  EXPECT_GT(folds(grid, {&a, &b}), 0);
}

TEST(UnfoldField, BesideAHeldFieldThatNearlyFoldsTheOthersGiveWayToNothing) {
  // The held field pulls one vertex 0.99 of an edge towards its neighbour
  // (no fold alone); the other squeezes x by 0.3 all round, and their sum
  // folds the triangles between them. There the other must almost vanish,
  // although the skin a ring further out keeps all of it (damped by a
  // constant factor, it kept 2 of them folded).
  const Mesh grid = flat_grid(41, 1.0);  // edges 0.05
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField a = field_on(grid, 0.26, [](const Vec3& p) {
    return (p - Vec3(0.2, 0, 0)).norm() < 1e-9 ? Vec3(0.99 * 0.05, 0, 0) : Vec3::Zero();
  });
  MuscleField b = field_on(grid, 0.9, [](const Vec3& p) { return Vec3(-0.3 * p.x(), 0, 0); });
  ASSERT_EQ(folds(grid, a), 0);
  ASSERT_GT(folds(grid, {&a, &b}), 0);
  const MuscleField a_before = a;
  EXPECT_EQ(unfold_fields({&a, &b}, grid, topo, 30, 1), 0);
  EXPECT_EQ(folds(grid, {&a, &b}), 0);
  EXPECT_EQ(a.displacement, a_before.displacement);
}

// What the fields then go through, as the jaw turns the skin after the
// muscles: every vertex within 0.5 of the centre moves by -share * its rest x.
AfterFields squeeze_after(const Mesh& mesh, double share) {
  return [&mesh, share](int v, const Vec3& p) {
    const Vec3 rest = mesh.vertices.row(v).transpose();
    return rest.norm() < 0.5 ? Vec3(p - Vec3(share * rest.x(), 0, 0)) : p;
  };
}

// The triangles the field then `then` turn over.
int folds_after(const Mesh& mesh, const MuscleField& f, const AfterFields& then) {
  Points x = mesh.vertices;
  for (size_t i = 0; i < f.vertices.size(); ++i) x.row(f.vertices[i]) += f.displacement[i].transpose();
  for (Eigen::Index v = 0; v < x.rows(); ++v) x.row(v) = then(static_cast<int>(v), x.row(v).transpose()).transpose();
  return turned_over_count(mesh, x);
}

TEST(UnfoldField, MendsAFieldThatFoldsOnlyWithWhatComesAfter) {
  // The field squeezes x by 0.7, what comes after by 0.4 more: neither
  // folds alone, together they do, and the field gives way.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField f = field_on(grid, 0.6, [](const Vec3& p) { return Vec3(-0.7 * p.x(), 0, 0); });
  const AfterFields then = squeeze_after(grid, 0.4), nothing = [](int, const Vec3& p) { return p; };
  ASSERT_EQ(folds(grid, f), 0);
  ASSERT_EQ(folds_after(grid, MuscleField{}, then), 0);
  ASSERT_GT(folds_after(grid, f, then), 20);
  const MuscleField before = f;
  EXPECT_EQ(unfold_fields({&f}, {1.0}, grid, topo, 30, 0, then), 0);
  EXPECT_EQ(folds_after(grid, f, then), 0);
  EXPECT_EQ(f.vertices, before.vertices);
  // (without it the field folds nothing and stays as it was)
  MuscleField g = before;
  EXPECT_EQ(unfold_fields({&g}, {1.0}, grid, topo, 30, 0, nothing), 0);
  EXPECT_EQ(g.displacement, before.displacement);
}

TEST(UnfoldField, LeavesWhatComesAfterToFoldOnItsOwn) {
  // What comes after squeezes x by 1.5 and folds on its own; the field,
  // a gentle squeeze, adds no fold of its own, so it stays as it is.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  MuscleField f = field_on(grid, 0.3, [](const Vec3& p) { return Vec3(0, 0.05 * (0.3 - p.norm()), 0); });
  const AfterFields then = squeeze_after(grid, 1.5);
  ASSERT_GT(folds_after(grid, MuscleField{}, then), 20);
  const MuscleField before = f;
  EXPECT_EQ(unfold_fields({&f}, {1.0}, grid, topo, 30, 0, then), 0);
  EXPECT_EQ(f.displacement, before.displacement);
}

TEST(UnfoldField, DampsHarderInsideAFieldThatStillFoldsEvenedOut) {
  // Grids jittered by up to 0.45 of an edge (thin triangles, as a decimated
  // head has), pulled towards one side by up to an edge, the pull rising
  // across less than two edges: at a cone's edge on a coarse mesh. On 3 of
  // these 400 the corners settled, evened out and damped at a constant rate,
  // where one triangle still turned over (ICT 7002 decimated to a quarter:
  // two thin triangles fanned at the levator labii superioris' edge).
  int folding = 0;
  for (unsigned seed = 1; seed <= 400; ++seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Mesh grid = flat_grid(15, 1.0);
    const double edge = 2.0 / 14;
    for (Eigen::Index v = 0; v < grid.vertices.rows(); ++v)
      if (grid.vertices.row(v).cwiseAbs().maxCoeff() < 0.99)
        grid.vertices.row(v) += Vec3(0.45 * edge * u(random), 0.45 * edge * u(random), 0).transpose();
    const Topology topo = build_topology(grid, 1e-9);
    const double pull = 0.5 * edge * (1 + u(random)), from = 0.3 * u(random), over = edge * (1 + 0.5 * u(random));
    MuscleField f = field_on(grid, 0.8, [&](const Vec3& p) {
      const double t = std::clamp((p.x() - from) / over, 0.0, 1.0);
      return Vec3(-pull * t * t * (3 - 2 * t), 0, 0);
    });
    if (folds(grid, f) == 0) continue;
    ++folding;
    EXPECT_EQ(unfold_field(f, grid, topo, 30), 0) << seed;
    EXPECT_EQ(folds(grid, f), 0) << seed;
  }
  EXPECT_GT(folding, 100);
}

TEST(UnfoldField, NeverLeavesMoreFoldsThanItFound) {
  // Scrambled fields, given too few rounds to mend them: easing can fold
  // triangles beside the ones it eases, but what comes back folds no more
  // than what went in, and the count returned is what it folds.
  const Mesh grid = flat_grid(21, 1.0);
  const Topology topo = build_topology(grid, 1e-9);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> jitter(-0.1, 0.1);
    MuscleField f = field_on(grid, 0.8, [&](const Vec3&) { return Vec3(jitter(random), jitter(random), 0); });
    const int before = folds(grid, f);
    for (int rounds : {1, 2, 3}) {
      MuscleField g = f;
      const int left = unfold_field(g, grid, topo, rounds);
      EXPECT_LE(left, before) << seed << " " << rounds;
      EXPECT_EQ(left, folds(grid, g)) << seed << " " << rounds;
    }
  }
}

}  // namespace
}  // namespace facerig
