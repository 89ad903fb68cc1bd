// Discrete differential geometry (Meyer, Desbrun, Schroeder, Barr 2002) on
// analytic surfaces whose curvature is known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "facerig/geometry.hpp"
#include "facerig/topology.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

struct Analysed {
  Mesh mesh;
  Topology topo;
  SurfaceFields fields;
};

Analysed analyse(Mesh m) {
  Analysed a{std::move(m), {}, {}};
  a.topo = build_topology(a.mesh, default_weld_tolerance(a.mesh));
  a.fields = compute_surface_fields(a.mesh, a.topo);
  return a;
}

TEST(TestMeshes, BuildersFaceOutwards) {
  // The sign of H depends on the winding; a wrong builder would make every
  // convexity test below meaningless.
  EXPECT_GT(signed_volume(icosphere(1.0, 2)), 0);
  EXPECT_GT(signed_volume(uv_sphere(1.0, 12, 24)), 0);
  EXPECT_GT(signed_volume(cube(1.0, 3)), 0);
  EXPECT_GT(signed_volume(obtuse_ellipsoid()), 0);
  EXPECT_GT(signed_volume(flat_bipyramid()), 0);
  // Volume of the polyhedral sphere is a little under 4/3 pi r^3 (inscribed).
  EXPECT_NEAR(signed_volume(icosphere(2.0, 4)), 4.0 / 3.0 * M_PI * 8.0, 0.01 * 4.0 / 3.0 * M_PI * 8.0);
  EXPECT_NEAR(signed_volume(cube(0.5, 4)), 1.0, 1e-12);
}

TEST(VertexNormals, AreTheSurfaceFieldsNormalsToTheLastBit) {
  // noise, and welded copies (a cube's faces stored apart) with it
  for (const Mesh& m : {jittered(icosphere(1.0, 3), 0.01, 1), jittered(cube(1.0, 4), 0.01, 2)}) {
    const Topology t = build_topology(m, default_weld_tolerance(m));
    EXPECT_EQ(vertex_normals(m, t), compute_surface_fields(m, t).normals);
  }
}

TEST(Curvature, SphereGaussianIsInverseRadiusSquared) {
  // Level 4 icosphere: 2562 vertices, edge ~ 0.08 r. Meyer's estimator has
  // O(h^2) error on such a near-regular mesh: measured worst case 0.14 % for K
  // and 0.001 % for H, so 1 % catches any real mistake (a wrong area rule is
  // off by 10 % or more, a missing 1/2 by 100 %) with margin for rounding.
  for (double r : {1.0, 7.5}) {
    const Analysed a = analyse(icosphere(r, 4));
    for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v) {
      ASSERT_NEAR(a.fields.gaussian[v] * r * r, 1.0, 0.01) << "r=" << r << " vertex " << v;
      ASSERT_NEAR(a.fields.mean[v] * r, 1.0, 0.01) << "r=" << r << " vertex " << v;
      // Area-weighted vertex normals of a sphere point along the radius.
      ASSERT_LT(angle_degrees(a.fields.normals.row(v).transpose(), vertex(a.mesh, v)), 0.5);
    }
  }
}

TEST(Curvature, ScalesWithRadius) {
  // The same triangulation at two radii: K scales exactly by 1/s^2 and H by
  // 1/s (angles are scale-free, areas scale by s^2); only rounding differs.
  const double s = 3.25;
  const Analysed a = analyse(icosphere(1.0, 3)), b = analyse(icosphere(s, 3));
  for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v) {
    ASSERT_NEAR(b.fields.gaussian[v] * s * s, a.fields.gaussian[v], 1e-9 * std::abs(a.fields.gaussian[v]));
    ASSERT_NEAR(b.fields.mean[v] * s, a.fields.mean[v], 1e-9 * std::abs(a.fields.mean[v]));
    ASSERT_NEAR(b.fields.area[v], a.fields.area[v] * s * s, 1e-9 * a.fields.area[v] * s * s);
  }
}

TEST(Curvature, GaussBonnetOnClosedMeshes) {
  // Sum of angle deficits of any closed genus-0 polyhedron is exactly
  // 2 pi chi = 4 pi (Descartes); only floating-point rounding remains.
  // The cube's faces are built separately: its copies carry their
  // representative's deficit, so the sum runs over representatives only.
  for (const Mesh& m : {icosphere(1.0, 3), uv_sphere(2.0, 16, 24), cube(1.0, 1), cube(1.0, 5), obtuse_ellipsoid(),
                        flat_bipyramid()}) {
    const Analysed a = analyse(m);
    double sum = 0;
    for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v)
      if (a.topo.representative[v] == v) sum += a.fields.angle_deficit[v];
    EXPECT_NEAR(sum, 4 * M_PI, 1e-9) << a.mesh.vertices.rows() << " vertices";
  }
}

TEST(Curvature, UvSphereAwayFromPoles) {
  // A UV sphere's triangles are long and thin near the poles; between 30 and
  // 150 degrees of polar angle the estimate is measured within 0.25 % on
  // 32 x 64: 2 %. The poles and their rings need only be positive.
  const double r = 2.0;
  const Analysed a = analyse(uv_sphere(r, 32, 64));
  for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v) {
    const double polar = std::acos(std::clamp(a.mesh.vertices(v, 2) / r, -1.0, 1.0)) * 180 / M_PI;
    ASSERT_GT(a.fields.gaussian[v], 0) << v;
    if (polar > 30 && polar < 150) ASSERT_NEAR(a.fields.gaussian[v] * r * r, 1.0, 0.02) << "vertex " << v;
  }
}

TEST(Curvature, CylinderIsDevelopableWithHalfMeanCurvature) {
  // A prism of planar rectangles (split into triangles) is developable: the
  // angles around an interior vertex sum to exactly 2 pi, so K = 0 up to
  // rounding. H = 1/(2r) for a cylinder, and on a regular prism the discrete
  // value is exact too: a circumferential edge of chord c and height h has
  // cot weight h/c, so |Laplacian| = (h/c) * c^2/r while the mixed area is
  // c*h, giving 2H = 1/r whatever the segment count (measured to 2e-14).
  // 1e-9 leaves only rounding.
  for (double r : {0.5, 4.0}) {
    const Analysed a = analyse(open_cylinder(r, 3 * r, 64, 20));
    int interior = 0;
    for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v) {
      if (a.topo.boundary[v]) continue;
      ++interior;
      ASSERT_NEAR(a.fields.gaussian[v] * r * r, 0.0, 1e-9) << "vertex " << v;
      // Positive: the cylinder bulges towards its outward normals.
      ASSERT_NEAR(a.fields.mean[v] * 2 * r, 1.0, 1e-9) << "vertex " << v;
    }
    EXPECT_EQ(interior, 64 * 19);
  }
}

TEST(Curvature, InsideOutCylinderIsConcave) {
  // The same cylinder with its triangles flipped (normals inwards): H < 0.
  Mesh m = open_cylinder(1.0, 3.0, 48, 10);
  m.triangles.col(1).swap(m.triangles.col(2));
  const Analysed a = analyse(m);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    if (!a.topo.boundary[v]) ASSERT_NEAR(a.fields.mean[v], -0.5, 1e-9);
}

TEST(Curvature, SaddleCentreIsNegative) {
  // z = x^2 - y^2 at the origin: K = -4, H = 0. A 41 x 41 grid over
  // [-1, 1]^2 (h = 0.05); the one-ring estimate at the centre is measured
  // at -3.975 (0.6 % off, the O(h^2) error); 5 % leaves room for rounding
  // and catches a wrong area (a full one-ring area instead of the mixed
  // area would give -4/3).
  const int n = 41;
  const Analysed a = analyse(saddle(n, 1.0));
  const int centre = (n / 2) + n * (n / 2);
  ASSERT_NEAR(a.mesh.vertices(centre, 0), 0.0, 1e-12);
  ASSERT_NEAR(a.mesh.vertices(centre, 1), 0.0, 1e-12);
  EXPECT_LT(a.fields.gaussian[centre], 0);
  EXPECT_NEAR(a.fields.gaussian[centre], -4.0, 0.2);
  EXPECT_NEAR(a.fields.mean[centre], 0.0, 1e-9);  // exactly 0 by the stencil's symmetry
  EXPECT_EQ(gaussian_sign(a.fields, 1e-6)[centre], -1);
}

TEST(Curvature, PlaneIsFlatEverywhere) {
  // Every angle sum in a plane is 2 pi (interior) or pi (straight rim), so K
  // and H are 0 to rounding. The four corners are the exception: their
  // deficit is the rim's turning angle pi/2 (the boundary term of
  // Gauss-Bonnet), which the fields report as is.
  const int n = 11;
  const Analysed a = analyse(flat_grid(n, 1.0));
  int rim = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = i + n * j;
      const bool corner = (i == 0 || i == n - 1) && (j == 0 || j == n - 1);
      ASSERT_TRUE(std::isfinite(a.fields.gaussian[v]) && std::isfinite(a.fields.mean[v])) << v;
      ASSERT_GT(a.fields.area[v], 0) << v;
      EXPECT_NEAR(a.fields.mean[v], 0.0, 1e-9) << v;
      EXPECT_NEAR(a.fields.normal_rate[v], 0.0, 1e-9) << v;
      EXPECT_NEAR(a.fields.normals(v, 2), 1.0, 1e-12) << v;
      if (corner) {
        EXPECT_NEAR(a.fields.angle_deficit[v], M_PI / 2, 1e-9) << v;
        continue;
      }
      rim += a.topo.boundary[v] ? 1 : 0;
      EXPECT_NEAR(a.fields.gaussian[v], 0.0, 1e-9) << v << (a.topo.boundary[v] ? " (rim)" : "");
    }
  EXPECT_EQ(rim, 4 * (n - 2));
}

TEST(Curvature, OpenRimOfCurvedPatchIsNotGarbage) {
  // On the rim of the cylinder (an open boundary of a curved surface) the
  // boundary rule (pi - angle sum) must give K = 0 too, not the large
  // spurious value the interior rule (2 pi - sum) would: the rim is straight
  // in the developed plane.
  const Analysed a = analyse(open_cylinder(1.0, 2.0, 40, 8));
  for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v) {
    if (!a.topo.boundary[v]) continue;
    ASSERT_NEAR(a.fields.gaussian[v], 0.0, 1e-9) << v;
    ASSERT_TRUE(std::isfinite(a.fields.mean[v])) << v;
  }
}

TEST(MixedArea, SumsToSurfaceAreaWithObtuseTriangles) {
  // Meyer's mixed area splits every triangle exactly among its corners
  // (Voronoi parts for non-obtuse triangles, 1/2 + 1/4 + 1/4 otherwise), so
  // the vertex areas add up to the surface area to rounding.
  for (const Mesh& m : {obtuse_ellipsoid(2), obtuse_ellipsoid(3), flat_bipyramid()}) {
    const int obtuse = obtuse_triangle_count(m);
    ASSERT_GT(obtuse, 0) << "the test mesh must contain obtuse triangles";
    const Analysed a = analyse(m);
    EXPECT_NEAR(a.fields.area.sum(), total_area(m), 1e-12 * total_area(m));
    for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) EXPECT_GT(a.fields.area[v], 0) << v;
  }
  // The ellipsoid mixes both kinds (acute triangles near its rim).
  const Mesh e = obtuse_ellipsoid(3);
  EXPECT_LT(obtuse_triangle_count(e), e.triangles.rows());
}

TEST(MixedArea, SumsToAreaOnOpenAndJitteredMeshes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  Mesh m = flat_grid(15, 1.0);
  const double h = 2.0 / 14;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    m.vertices(v, 0) += jitter(rng) * h;
    m.vertices(v, 1) += jitter(rng) * h;
    m.vertices(v, 2) += jitter(rng) * h;
  }
  ASSERT_GT(obtuse_triangle_count(m), 0);
  const Analysed a = analyse(m);
  EXPECT_NEAR(a.fields.area.sum(), total_area(m), 1e-12 * total_area(m));
}

TEST(Curvature, NormalRateOnSphereIsInverseRadius) {
  // Exact unit normals of a sphere are x / r, so |n_i - n_j| / |x_i - x_j|
  // = 1/r. Area-weighted vertex normals are only first-order accurate on an
  // irregular star, so the ratio is off by a constant that does not shrink
  // with refinement (measured 0.937 .. 1.093 at levels 3, 4 and 5): 12 %
  // still tells 1/r from 0 or 2/r. It scales exactly as 1/r.
  const double r = 2.5;
  const Analysed a = analyse(icosphere(r, 3)), b = analyse(icosphere(1.0, 3));
  for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v) {
    ASSERT_NEAR(a.fields.normal_rate[v] * r, 1.0, 0.12);
    ASSERT_NEAR(a.fields.normal_rate[v] * r, b.fields.normal_rate[v], 1e-9);
  }
}

TEST(Curvature, WeldedCopiesCarryTheirRepresentativesValues) {
  // A cube whose faces were built separately: corner copies must share K.
  const Analysed a = analyse(cube(1.0, 2));
  for (Eigen::Index v = 0; v < a.mesh.vertices.rows(); ++v) {
    const int r = a.topo.representative[v];
    EXPECT_EQ(a.fields.gaussian[v], a.fields.gaussian[r]);
    EXPECT_EQ(a.fields.mean[v], a.fields.mean[r]);
    // A cube corner: three right angles, deficit pi/2; edge and face
    // vertices are flat in the developed sense (K = 0).
    const Vec3 p = vertex(a.mesh, v).cwiseAbs();
    const int on_faces = (p.array() > 1 - 1e-12).count();
    EXPECT_NEAR(a.fields.angle_deficit[v], on_faces == 3 ? M_PI / 2 : 0.0, 1e-9) << v;
  }
}

TEST(Curvature, IsolatedVertexGetsZeros) {
  Mesh m = flat_grid(3, 1.0);
  Mesh extra = m;
  extra.vertices.conservativeResize(m.vertices.rows() + 1, 3);
  extra.vertices.row(m.vertices.rows()) << 5, 5, 5;
  const Analysed a = analyse(extra);
  const Eigen::Index lone = m.vertices.rows();
  EXPECT_EQ(a.fields.gaussian[lone], 0);
  EXPECT_EQ(a.fields.mean[lone], 0);
  EXPECT_EQ(a.fields.normals.row(lone).norm(), 0);
}

TEST(GaussianSign, ThresholdsTheAngleDeficit) {
  SurfaceFields f;
  f.angle_deficit.resize(7);
  f.angle_deficit << -0.5, -1e-4, 0.0, 1e-4, 0.3, -2e-3, 2e-3;
  const Eigen::VectorXi s = gaussian_sign(f, 1e-3);
  Eigen::VectorXi expected(7);
  expected << -1, 0, 0, 0, 1, -1, 1;
  EXPECT_EQ(s, expected);
  // flat_angle 0: only exact zeros are flat.
  const Eigen::VectorXi s0 = gaussian_sign(f, 0.0);
  EXPECT_EQ(s0[1], -1);
  EXPECT_EQ(s0[3], 1);
}

TEST(GaussianSign, OnAnalyticSurfaces) {
  const Analysed sphere = analyse(icosphere(1.0, 2));
  EXPECT_TRUE((gaussian_sign(sphere.fields, 1e-6).array() == 1).all());
  const Analysed plane = analyse(flat_grid(9, 1.0));
  const Eigen::VectorXi s = gaussian_sign(plane.fields, 1e-6);
  for (int v = 0; v < 81; ++v) {
    const bool corner = v == 0 || v == 8 || v == 72 || v == 80;
    EXPECT_EQ(s[v], corner ? 1 : 0) << v;
  }
}

TEST(EqualizeHistogram, RanksAreMonotoneTiedAndInUnitRange) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> level(0, 40);  // many ties
  Eigen::VectorXd x(500);
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = level(rng) * 0.37 - 3.0;
  const Eigen::VectorXd q = equalize_histogram(x);
  ASSERT_EQ(q.size(), x.size());
  EXPECT_GE(q.minCoeff(), 0.0);
  EXPECT_LE(q.maxCoeff(), 1.0);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      if (x[i] == x[j]) ASSERT_EQ(q[i], q[j]);
      if (x[i] < x[j]) ASSERT_LT(q[i], q[j]);
    }
}

TEST(EqualizeHistogram, DistinctValuesSpreadEvenly) {
  Eigen::VectorXd x(5);
  x << 10.0, -2.0, 3.5, 100.0, 0.0;
  const Eigen::VectorXd q = equalize_histogram(x);
  Eigen::VectorXd expected(5);
  expected << 0.75, 0.0, 0.5, 1.0, 0.25;  // rank / (n - 1)
  EXPECT_TRUE(q.isApprox(expected, 1e-12)) << q.transpose();
  // Ties take the mean of their ranks: {1, 1, 2} -> ranks 0, 1 -> 0.25, 0.25, 1.
  Eigen::VectorXd t(3);
  t << 1.0, 1.0, 2.0;
  const Eigen::VectorXd qt = equalize_histogram(t);
  EXPECT_DOUBLE_EQ(qt[0], 0.25);
  EXPECT_DOUBLE_EQ(qt[1], 0.25);
  EXPECT_DOUBLE_EQ(qt[2], 1.0);
}

TEST(EqualizeHistogram, DegenerateInputs) {
  EXPECT_EQ(equalize_histogram(Eigen::VectorXd()).size(), 0);
  Eigen::VectorXd one(1);
  one << 42.0;
  EXPECT_DOUBLE_EQ(equalize_histogram(one)[0], 0.5);
  const Eigen::VectorXd flat = equalize_histogram(Eigen::VectorXd::Constant(10, 3.0));
  EXPECT_TRUE((flat.array() == flat[0]).all());
  EXPECT_GE(flat[0], 0.0);
  EXPECT_LE(flat[0], 1.0);
}

}  // namespace
}  // namespace facerig
