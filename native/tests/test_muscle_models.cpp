// Waters' linear and sphincter muscles: fall-offs, zones, superposition.
#include <gtest/gtest.h>

#include <cmath>

#include "facerig/muscle_models.hpp"

namespace facerig {
namespace {

Points points(std::initializer_list<Vec3> ps) {
  Points out(static_cast<Eigen::Index>(ps.size()), 3);
  Eigen::Index i = 0;
  for (const Vec3& p : ps) out.row(i++) = p.transpose();
  return out;
}

// Origin at 0, insertion at x = 4: length 4; fall-off starts at 3, ends at 5.
LinearMuscle muscle() {
  LinearMuscle m;
  m.name = "test";
  m.origin = Vec3::Zero();
  m.insertion = Vec3(4, 0, 0);
  m.zone_angle = M_PI / 6;
  m.falloff_start = 3;
  m.falloff_end = 5;
  m.strength = 0.1;
  return m;
}

// The displacement of the single point p at full contraction (zero when not reached).
Vec3 moved(const LinearMuscle& m, const Vec3& p) {
  const MuscleField f = linear_field(m, points({p}));
  return f.vertices.empty() ? Vec3::Zero() : f.displacement[0];
}

TEST(LinearMuscle, PullsTowardsTheOriginMostAtTheFalloffStart) {
  const LinearMuscle m = muscle();
  // On the axis at D = Rs: A = R = 1, so it moves strength * length = 0.4 towards V1.
  EXPECT_TRUE(moved(m, {3, 0, 0}).isApprox(Vec3(-0.4, 0, 0), 1e-12));
  // Half way to Rs: R = cos(pi/4).
  EXPECT_NEAR(moved(m, {1.5, 0, 0}).norm(), 0.4 * std::cos(M_PI / 4), 1e-12);
  // Half way from Rs to Rf: the raised cosine is at one half.
  EXPECT_NEAR(moved(m, {4, 0, 0}).norm(), 0.4 * 0.5, 1e-12);
  // Always along (V1 - p).
  const Vec3 p(3, 0.5, -0.3);
  const Vec3 d = moved(m, p);
  EXPECT_NEAR(d.normalized().dot(-p.normalized()), 1.0, 1e-12);
}

TEST(LinearMuscle, OuterFalloffsAreRaisedCosinesThatMeetZeroFlat) {
  const LinearMuscle m = muscle();
  // At D = Rs and mu = zone / 2: A = (1 + cos(pi / 2)) / 2 = 1/2.
  const double mu = m.zone_angle / 2;
  EXPECT_NEAR(moved(m, 3 * Vec3(std::cos(mu), std::sin(mu), 0)).norm(), 0.4 * 0.5, 1e-12);
  // Near the cone's edge and Rf the movement fades quadratically: 0.1 % from
  // the edge it is of the order of 1e-6 of the peak, no seam and no crease.
  const double edge = m.zone_angle * 0.999;
  EXPECT_LT(moved(m, 3 * Vec3(std::cos(edge), 0, std::sin(edge))).norm(), 1e-5);
  EXPECT_LT(moved(m, {4.998, 0, 0}).norm(), 1e-5);
  // Monotone in between.
  double last = 1e9;
  for (double t = 0.0; t < 1.0; t += 0.1) {
    const double a = t * m.zone_angle;
    const double now = moved(m, 3 * Vec3(std::cos(a), std::sin(a), 0)).norm();
    EXPECT_LE(now, last + 1e-15);
    last = now;
  }
}

TEST(LinearMuscle, OnlyItsZoneMoves) {
  const LinearMuscle m = muscle();
  const Points rest = points({{3, 0, 0}, {3, 3, 0}, {6, 0, 0}, {-3, 0, 0}, {0, 0, 0}});
  const MuscleField f = linear_field(m, rest);
  ASSERT_EQ(f.vertices, std::vector<int>({0}));  // off the cone, beyond Rf, behind V1, at V1
  const std::vector<char> none(5, 0);
  EXPECT_TRUE(linear_field(m, rest, &none).vertices.empty());
}

// muscle() bound by the plane y = 0, across along z over half a width of
// 1, giving way by up to 0.2 there (a lip's muscle, the slit, the mouth's
// corners), its pull fading out over `band` past the plane; and `free`, the
// same without a bound.
LinearMuscle bounded(double band, LinearMuscle& free) {
  LinearMuscle m = muscle();
  m.zone_angle = M_PI / 3;
  m.bound_point = Vec3(3, 0, 0);
  m.bound_normal = Vec3(0, 1, 0);
  m.bound_across = Vec3(0, 0, 1);
  m.bound_half = 1;
  m.bound_margin = 0.2;
  m.bound_band = band;
  free = m;
  free.bound_normal = Vec3::Zero();
  return m;
}

TEST(LinearMuscle, ABoundStopsItAtAPlaneGivingWayTowardsItsEnds) {
  LinearMuscle free;
  const LinearMuscle m = bounded(0, free);
  for (const Vec3& p : {Vec3(3, 0.3, 0), Vec3(3, 0, 0), Vec3(3, -0.15, 1.2)})  // on its side, on the plane, given way to
    EXPECT_TRUE(moved(m, p).isApprox(moved(free, p))) << p.transpose();
  for (const Vec3& p : {Vec3(3, -0.3, 0), Vec3(3, -0.1, 0.5), Vec3(3, -0.25, 1.2)}) {
    EXPECT_GT(moved(free, p).norm(), 0) << p.transpose();
    EXPECT_EQ(moved(m, p), Vec3::Zero()) << p.transpose();
  }
}

TEST(LinearMuscle, ABoundsBandFadesThePullOutPastItsPlane) {
  // A band of 0.2: on its side and on the plane (or the plane given way to)
  // the skin moves as without a bound, half at half the band past it,
  // nothing beyond the band, and nothing jumps in between (a smoothstep: its
  // slope is at most 1.5 / band).
  LinearMuscle free;
  const LinearMuscle m = bounded(0.2, free);
  for (const Vec3& p : {Vec3(3, 0.1, 0), Vec3(3, 0, 0), Vec3(3, -0.2, 1.2)})
    EXPECT_TRUE(moved(m, p).isApprox(moved(free, p))) << p.transpose();
  for (const Vec3& p : {Vec3(3, -0.1, 0), Vec3(3, -0.3, 1.2)})
    EXPECT_TRUE(moved(m, p).isApprox(0.5 * moved(free, p))) << p.transpose();
  for (const Vec3& p : {Vec3(3, -0.2, 0), Vec3(3, -0.4, 1.2)}) {
    EXPECT_GT(moved(free, p).norm(), 0) << p.transpose();
    EXPECT_EQ(moved(m, p), Vec3::Zero()) << p.transpose();
  }
  const double step = 0.01;
  for (double y = -0.3; y < 0.1; y += step) {
    const double share = moved(m, Vec3(3, y + step, 0)).norm() / moved(free, Vec3(3, y + step, 0)).norm() -
                         moved(m, Vec3(3, y, 0)).norm() / moved(free, Vec3(3, y, 0)).norm();
    EXPECT_GE(share, 0) << y;
    EXPECT_LE(share, 1.5 * step / m.bound_band + 1e-12) << y;
  }
}

TEST(LinearMuscle, AlongSkinBendsThePullTowardsTheSurfaceByTheSameAmount) {
  // Skin in the plane z = 0.5 above the muscle's axis (normal +z): the
  // straight pull to V1 dips into it.
  LinearMuscle m = muscle();
  const Points rest = points({{3, 0.2, 0.5}});
  const SkinNormal up = [](int) { return Vec3(0, 0, 1); };
  const Vec3 straight = linear_field(m, rest).displacement[0];
  ASSERT_LT(straight.z(), -0.04);
  for (double share : {0.5, 1.0}) {
    m.along_skin = share;
    const Vec3 bent = linear_field(m, rest, nullptr, up).displacement[0];
    EXPECT_NEAR(bent.norm(), straight.norm(), 1e-12) << share;
    // the part across the skin shrinks by the share, the part along it keeps its way
    const Vec3 u = straight.normalized(), b = bent.normalized();
    EXPECT_NEAR(b.z() / std::hypot(b.x(), b.y()), (1 - share) * u.z() / std::hypot(u.x(), u.y()), 1e-12) << share;
    EXPECT_NEAR(b.y() / b.x(), u.y() / u.x(), 1e-12) << share;
  }
  // Where the skin has no normal (zero) the pull stays straight.
  const SkinNormal none = [](int) { return Vec3::Zero().eval(); };
  EXPECT_TRUE(linear_field(m, rest, nullptr, none).displacement[0].isApprox(straight, 1e-12));
}

TEST(LinearMuscle, RunsOfVerticesSkipOnlyWhatLiesBeyondTheFalloff) {
  // 1000 points on a 10 x 10 x 10 lattice around the muscle, listed row by
  // row (runs of 64 span rows: some boxes lie beyond the fall-off, some not).
  Points rest(1000, 3);
  for (int i = 0; i < 1000; ++i) rest.row(i) = Vec3(i % 10 - 2.0, (i / 10) % 10 - 4.5, i / 100 - 4.5).transpose() * 1.6;
  const VertexRuns runs = vertex_runs(rest);
  ASSERT_EQ(runs.low.size(), 16u);  // 15 of 64 and one of 40
  LinearMuscle m = muscle();
  m.zone_angle = M_PI / 2.5;
  int beyond = 0;
  for (size_t r = 0; r < runs.low.size(); ++r) beyond += runs.distance2(r, m.origin) >= m.falloff_end * m.falloff_end;
  ASSERT_GT(beyond, 0);
  const MuscleField all = linear_field(m, rest), skipping = linear_field(m, rest, nullptr, nullptr, &runs);
  ASSERT_GT(all.vertices.size(), 10u);
  EXPECT_EQ(skipping.vertices, all.vertices);
  EXPECT_EQ(skipping.displacement, all.displacement);
}

TEST(LinearMuscle, RefusesMusclesWithoutAShape) {
  LinearMuscle m = muscle();
  m.insertion = m.origin;
  EXPECT_THROW(linear_field(m, points({{1, 0, 0}})), InputError);
  m = muscle();
  m.falloff_end = m.falloff_start;
  EXPECT_THROW(linear_field(m, points({{1, 0, 0}})), InputError);
  m = muscle();
  m.bound_normal = Vec3(0, 1, 0);
  m.bound_half = 0;
  EXPECT_THROW(linear_field(m, points({{1, 0, 0}})), InputError);
  m.bound_half = 1;
  m.bound_band = -0.1;
  EXPECT_THROW(linear_field(m, points({{1, 0, 0}})), InputError);
  // along the skin: a share outside [0, 1], or no normals to bend it by
  m = muscle();
  m.along_skin = 1.5;
  const SkinNormal up = [](int) { return Vec3(0, 0, 1); };
  EXPECT_THROW(linear_field(m, points({{1, 0, 0}}), nullptr, up), InputError);
  m.along_skin = 0.5;
  EXPECT_THROW(linear_field(m, points({{1, 0, 0}})), InputError);
}

TEST(SphincterMuscle, DrawsTheEllipseTowardsItsCentreFadingWithDepth) {
  SphincterMuscle s;
  s.name = "oris";
  s.centre = Vec3(1, 1, 0);
  s.lx = 2;
  s.ly = 1;
  s.depth = 0.5;
  s.strength = 0.3;
  const Points rest = points({{1, 1, 0}, {2, 1, 0}, {1, 1.5, 0.2}, {3.5, 1, 0}, {2, 1, 0.8}});
  const MuscleField f = sphincter_field(s, rest);
  ASSERT_EQ(f.vertices, std::vector<int>({0, 1, 2}));  // outside the ellipse and off the plane stay
  EXPECT_TRUE(f.displacement[0].isZero());              // the centre stays
  // (1, 0) from the centre: r = 0.5, moves 0.3 * 0.5 * 1 towards it.
  EXPECT_TRUE(f.displacement[1].isApprox(Vec3(-0.15, 0, 0), 1e-12));
  // (0, 0.5): r = 0.5, in-plane only (the 0.2 off the plane is not pulled),
  // and faded by (1 - (0.2 / 0.5)^2)^2 for being that far off it.
  EXPECT_TRUE(f.displacement[2].isApprox(Vec3(0, -0.075 * 0.84 * 0.84, 0), 1e-12));
}

TEST(SphincterMuscle, AProtrusionPushesTheCentreForwardsFadingFlatToTheRimAndTheDepth) {
  SphincterMuscle s;
  s.name = "pursed";
  s.lx = 2;
  s.ly = 1;
  s.depth = 0.5;
  s.strength = 0.3;
  s.protrusion = 0.4;
  s.forward = Vec3(0, 0.6, 0.8);  // the push need not be the plane's normal
  // centre; r^2 = 0.25 in the plane; h = 0.25 (half the depth) off it; just
  // inside the rim, and just inside the depth.
  const Points rest = points({{0, 0, 0}, {1, 0, 0}, {0, 0, 0.25}, {1.999, 0, 0}, {0, 0, 0.499}});
  const MuscleField f = sphincter_field(s, rest);
  ASSERT_EQ(f.vertices.size(), 5u);
  EXPECT_TRUE(f.displacement[0].isApprox(0.4 * s.forward, 1e-12));
  // the pull in the plane as without a protrusion, plus (1 - r^2)^2 of the push
  EXPECT_TRUE(f.displacement[1].isApprox(Vec3(-0.15, 0, 0) + 0.4 * 0.75 * 0.75 * s.forward, 1e-12));
  EXPECT_TRUE(f.displacement[2].isApprox(0.4 * 0.75 * 0.75 * s.forward, 1e-12));
  // (1 - r^2)^2 falls to zero with zero slope: about 1e-6 of the push there
  EXPECT_LT((f.displacement[3] - Vec3(-0.3 * (1 - 0.9995) * 1.999, 0, 0)).norm(), 1e-5 * s.protrusion);
  EXPECT_LT(f.displacement[4].norm(), 1e-4 * s.protrusion);
  s.protrusion = 0;
  const MuscleField flat = sphincter_field(s, rest);
  EXPECT_TRUE(flat.displacement[0].isZero());
  EXPECT_TRUE(flat.displacement[2].isZero());  // off the plane, not pulled
}

TEST(SphincterMuscle, RefusesAProtrusionWithoutADirectionOrBelowZero) {
  SphincterMuscle s;
  s.name = "pursed";
  const Points rest = points({{0, 0, 0}});
  s.protrusion = 0.1;  // forward left at zero
  EXPECT_THROW(sphincter_field(s, rest), InputError);
  s.forward = Vec3(0, 0, 2);  // not unit
  EXPECT_THROW(sphincter_field(s, rest), InputError);
  s.forward = Vec3::UnitZ();
  s.protrusion = -0.1;
  EXPECT_THROW(sphincter_field(s, rest), InputError);
  s.protrusion = std::nan("");
  EXPECT_THROW(sphincter_field(s, rest), InputError);
  s.protrusion = 0.1;
  EXPECT_NO_THROW(sphincter_field(s, rest));
}

TEST(MuscleFields, ContractionsAddLinearlyAndInOrder) {
  const LinearMuscle m = muscle();
  SphincterMuscle s;
  s.centre = Vec3(3, 0, 0);
  s.lx = s.ly = 1;
  const Points rest = points({{3, 0.5, 0}, {9, 9, 9}});
  const std::vector<MuscleField> fields = {linear_field(m, rest), sphincter_field(s, rest)};
  const Points both = apply_fields(rest, fields, {0.5, 1.0});
  const Vec3 expected = rest.row(0).transpose() + 0.5 * fields[0].displacement[0] + fields[1].displacement[0];
  EXPECT_TRUE(both.row(0).transpose().isApprox(expected, 1e-12));
  EXPECT_TRUE(both.row(1).isApprox(rest.row(1)));  // reached by neither
  EXPECT_TRUE(apply_fields(rest, fields, {0, 0}).isApprox(rest));
  EXPECT_THROW(apply_fields(rest, fields, {1.0}), InputError);
  EXPECT_THROW(apply_fields(rest, fields, {std::nan(""), 0}), InputError);
}

}  // namespace
}  // namespace facerig
