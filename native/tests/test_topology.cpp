// Welding, one-rings, boundaries and connected parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <set>

#include "facerig/geometry.hpp"
#include "facerig/topology.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

std::set<int> ring_of(const Topology& t, int v) {
  std::set<int> s;
  t.for_each_neighbour(v, [&](int j) { s.insert(j); });
  return s;
}

// Two triangles of a unit square that share no indices: (0 1 2) and (3 4 5)
// with 3 and 4 at the positions of 2 and 1 (a UV seam along the diagonal).
Mesh split_square(double offset = 0.0) {
  return make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1 + offset, 0}, {1 + offset, 0, 0}, {0, 1, 0}},
                   {{0, 1, 2}, {3, 5, 4}});
}

TEST(Topology, WeldsDuplicatePositions) {
  const Mesh m = split_square();
  const Topology t = build_topology(m, default_weld_tolerance(m));
  ASSERT_EQ(t.vertex_count(), 6);
  EXPECT_EQ(t.representative[3], t.representative[2]);
  EXPECT_EQ(t.representative[4], t.representative[1]);
  EXPECT_EQ(t.representative[0], 0);
  EXPECT_EQ(t.representative[5], 5);
  EXPECT_EQ(t.part_count, 1);
  for (int v = 0; v < 6; ++v) EXPECT_EQ(t.part[v], 0);
  // After welding the diagonal is an interior edge: 1's ring holds 0, 2, 5.
  const int one = t.representative[1];
  EXPECT_EQ(ring_of(t, one), (std::set<int>{0, t.representative[2], 5}));
  // welded_triangle reports the representatives.
  const Eigen::Vector3i w = welded_triangle(m, t, 1);
  EXPECT_EQ(w, Eigen::Vector3i(t.representative[3], 5, t.representative[4]));
  // Each representative is its own representative.
  for (int v = 0; v < 6; ++v) EXPECT_EQ(t.representative[t.representative[v]], t.representative[v]);
}

TEST(Topology, WeldToleranceDecides) {
  // 1e-10 apart: welded by a tolerance of 1e-7; 1e-3 apart: not welded.
  const Mesh close = split_square(1e-10);
  EXPECT_EQ(build_topology(close, 1e-7).part_count, 1);
  const Mesh apart = split_square(1e-3);
  const Topology t = build_topology(apart, 1e-7);
  EXPECT_EQ(t.part_count, 2);
  EXPECT_NE(t.representative[3], t.representative[2]);
  // Tolerance 0 welds nothing, even exact duplicates.
  EXPECT_EQ(build_topology(split_square(), 0.0).part_count, 2);
}

TEST(Topology, DefaultWeldToleranceScalesWithTheMesh) {
  const Mesh a = icosphere(1.0, 1), b = transformed(a, Eigen::Matrix3d::Identity(), 1000.0);
  EXPECT_NEAR(default_weld_tolerance(b) / default_weld_tolerance(a), 1000.0, 1e-6);
  EXPECT_GT(default_weld_tolerance(a), 0);
  EXPECT_LT(default_weld_tolerance(a), 1e-5);  // far below any real edge (0.6 here)
}

TEST(Topology, OnlyTheRimOfAnOpenGridIsBoundary) {
  const int n = 8;
  const Mesh m = flat_grid(n, 1.0);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool rim = i == 0 || j == 0 || i == n - 1 || j == n - 1;
      EXPECT_EQ(bool(t.boundary[i + n * j]), rim) << i << "," << j;
    }
  EXPECT_EQ(t.part_count, 1);
}

TEST(Topology, ClosedSphereHasNoBoundaryAndSymmetricRings) {
  const Mesh m = icosphere(1.0, 3);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  int valence5 = 0;
  for (int v = 0; v < t.vertex_count(); ++v) {
    EXPECT_FALSE(t.boundary[v]);
    const auto r = ring_of(t, v);
    EXPECT_EQ(r.size(), size_t(t.ring_offsets[v + 1] - t.ring_offsets[v])) << "duplicate neighbour at " << v;
    EXPECT_FALSE(r.count(v)) << "self loop at " << v;
    for (int j : r) EXPECT_TRUE(ring_of(t, j).count(v)) << v << " -> " << j;
    // Icosphere: 12 valence-5 vertices, every other valence 6; as many faces as neighbours.
    EXPECT_TRUE(r.size() == 5 || r.size() == 6);
    valence5 += r.size() == 5;
    EXPECT_EQ(t.face_offsets[v + 1] - t.face_offsets[v], int(r.size()));
  }
  EXPECT_EQ(valence5, 12);
  // Every incident face really contains the vertex.
  for (int v = 0; v < t.vertex_count(); ++v)
    for (int k = t.face_offsets[v]; k < t.face_offsets[v + 1]; ++k) {
      const Eigen::Vector3i f = welded_triangle(m, t, t.faces[k]);
      EXPECT_TRUE(f[0] == v || f[1] == v || f[2] == v);
    }
}

TEST(Topology, CountsSeparatePartsAndTheirAreas) {
  const Mesh a = icosphere(1.0, 2), b = icosphere(2.0, 2, Vec3(10, 0, 0));
  const Mesh m = combine(a, b);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  EXPECT_EQ(t.part_count, 2);
  EXPECT_EQ(t.part[0], t.part[a.vertices.rows() - 1]);
  EXPECT_NE(t.part[0], t.part[a.vertices.rows()]);
  const std::vector<double> area = part_areas(m, t);
  ASSERT_EQ(area.size(), 2u);
  EXPECT_NEAR(area[t.part[0]], total_area(a), 1e-9);
  EXPECT_NEAR(area[t.part[a.vertices.rows()]], total_area(b), 1e-9);
  EXPECT_NEAR(area[t.part[a.vertices.rows()]] / area[t.part[0]], 4.0, 1e-9);
}

TEST(Topology, TouchingSpheresWeldIntoOnePart) {
  // Two spheres sharing exactly one vertex position (a kissing point) are one
  // part after welding; it is the weld, not the triangles, that joins them.
  const Mesh a = icosphere(1.0, 1);
  // Vertex 3 of the icosahedron sits at (1, -t, 0)/|.|; place the second
  // sphere so its vertex 0 = (-1, t, 0)/|.| lands on it.
  const Vec3 shift = vertex(a, 3) - vertex(a, 0);
  const Mesh m = combine(a, icosphere(1.0, 1, shift));
  EXPECT_EQ(build_topology(m, default_weld_tolerance(m)).part_count, 1);
  EXPECT_EQ(build_topology(m, 0.0).part_count, 2);
}

TEST(Topology, NonManifoldEdgeIsFlaggedWithoutCrashing) {
  // Three triangles on the edge (0, 1): a fin, as in studio meshes.
  const Mesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}},
                           {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const Topology t = build_topology(m, default_weld_tolerance(m));
  EXPECT_TRUE(t.boundary[0]);
  EXPECT_TRUE(t.boundary[1]);
  EXPECT_EQ(t.part_count, 1);
  EXPECT_EQ(ring_of(t, 0), (std::set<int>{1, 2, 3, 4}));
  EXPECT_EQ(t.face_offsets[1] - t.face_offsets[0], 3);
  const SurfaceFields f = compute_surface_fields(m, t);
  EXPECT_TRUE(f.gaussian.allFinite());
  EXPECT_TRUE(f.mean.allFinite());
  EXPECT_TRUE(f.normal_rate.allFinite());
  EXPECT_NEAR(f.area.sum(), total_area(m), 1e-12);
}

TEST(Topology, DegenerateTrianglesAreIgnored) {
  // A triangle whose corners weld into two vertices has no edges or faces.
  Mesh m = flat_grid(3, 1.0);
  const Eigen::Index n = m.vertices.rows();
  m.vertices.conservativeResize(n + 1, 3);
  m.vertices.row(n) = m.vertices.row(0);  // a copy of vertex 0
  m.triangles.conservativeResize(m.triangles.rows() + 1, 3);
  m.triangles.row(m.triangles.rows() - 1) << 0, static_cast<int>(n), 1;
  const Topology t = build_topology(m, default_weld_tolerance(m));
  EXPECT_EQ(t.representative[n], 0);
  EXPECT_EQ(t.face_offsets[1] - t.face_offsets[0], 2);  // only the grid's two triangles at the corner
  const SurfaceFields f = compute_surface_fields(m, t);
  EXPECT_TRUE(f.gaussian.allFinite());
}

TEST(Topology, ZeroAreaAndDoubledTrianglesAreLeftOut) {
  // On a sphere: a sliver along an edge (its third corner a new vertex at
  // the edge's midpoint) and a copy of a triangle wound the other way. Both
  // are left out (winding 0): the sphere stays closed, its curvature as it was.
  const Mesh sphere = icosphere(1.0, 2);
  Mesh m = sphere;
  const Eigen::Index n = m.vertices.rows(), T = m.triangles.rows();
  m.vertices.conservativeResize(n + 1, 3);
  m.vertices.row(n) = 0.5 * (m.vertices.row(m.triangles(0, 0)) + m.vertices.row(m.triangles(0, 1)));
  m.triangles.conservativeResize(T + 2, 3);
  m.triangles.row(T) << m.triangles(0, 0), static_cast<int>(n), m.triangles(0, 1);
  m.triangles.row(T + 1) << m.triangles(5, 0), m.triangles(5, 2), m.triangles(5, 1);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  EXPECT_EQ(t.winding[T], 0);
  EXPECT_EQ(t.winding[T + 1], 0);
  for (Eigen::Index k = 0; k < T; ++k) ASSERT_EQ(t.winding[k], 1) << k;
  for (Eigen::Index v = 0; v < n; ++v) ASSERT_FALSE(t.boundary[v]) << v;
  EXPECT_EQ(t.face_offsets[n + 1] - t.face_offsets[n], 0);  // the sliver's corner: alone
  const SurfaceFields a = compute_surface_fields(sphere, build_topology(sphere, default_weld_tolerance(sphere)));
  const SurfaceFields b = compute_surface_fields(m, t);
  EXPECT_TRUE(b.gaussian.head(n).isApprox(a.gaussian, 1e-12));
  EXPECT_TRUE(b.normal_rate.head(n).isApprox(a.normal_rate, 1e-12));
}

TEST(Topology, FlippedTrianglesTakeTheirNeighboursWinding) {
  // Every third triangle of a sphere wound the other way: -1 for those, the
  // normals as the consistent sphere's. A consistently inside-out sphere
  // keeps its own winding (+1 everywhere: H < 0 there, as test_geometry expects).
  const Mesh sphere = icosphere(1.0, 3);
  Mesh m = sphere;
  for (Eigen::Index k = 0; k < m.triangles.rows(); k += 3) std::swap(m.triangles(k, 1), m.triangles(k, 2));
  const Topology t = build_topology(m, default_weld_tolerance(m));
  for (Eigen::Index k = 0; k < m.triangles.rows(); ++k) ASSERT_EQ(t.winding[k], k % 3 == 0 ? -1 : 1) << k;
  const SurfaceFields a = compute_surface_fields(sphere, build_topology(sphere, default_weld_tolerance(sphere)));
  const SurfaceFields b = compute_surface_fields(m, t);
  EXPECT_TRUE(b.normals.isApprox(a.normals, 1e-12));
  EXPECT_TRUE(b.mean.isApprox(a.mean, 1e-12));
  Mesh inside_out = sphere;
  inside_out.triangles.col(1).swap(inside_out.triangles.col(2));
  const Topology u = build_topology(inside_out, default_weld_tolerance(inside_out));
  for (signed char w : u.winding) ASSERT_EQ(w, 1);
}

TEST(Topology, AFoldIsKeptAsTheFileWindsIt) {
  // Two triangles on the same edge, both running 0 -> 1. Turned round, the
  // second would face away from the first: folded back flat on it (cosine
  // near +1), or bent by 120 degrees (the normals as stored 120 degrees apart).
  // Neither is a flipped face of a smooth surface, so both keep the file's
  // winding. Bent by 20 degrees only, the second is a flipped face.
  for (const auto& [angle, flipped] : {std::pair{5.0, false}, std::pair{120.0, false}, std::pair{160.0, true}}) {
    Mesh m;
    const double a = angle * M_PI / 180;
    m.vertices.resize(4, 3);
    m.vertices << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, std::cos(a), std::sin(a);
    m.triangles.resize(2, 3);
    m.triangles << 0, 1, 2, 0, 1, 3;
    const Topology t = build_topology(m, default_weld_tolerance(m));
    EXPECT_EQ(t.winding[0] * t.winding[1], flipped ? -1 : 1) << angle;
  }
}

TEST(Topology, AStrayVertexDoesNotSetTheWeldTolerance) {
  // A loose vertex at 1e30 that no triangle uses: the tolerance stays the
  // sphere's, so its vertices are not welded into one.
  Mesh m = icosphere(1.0, 2);
  const double own = default_weld_tolerance(m);
  m.vertices.conservativeResize(m.vertices.rows() + 1, 3);
  m.vertices.row(m.vertices.rows() - 1) = Eigen::RowVector3d::Constant(1e30);
  EXPECT_EQ(default_weld_tolerance(m), own);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  EXPECT_EQ(t.part_count, 2);  // the sphere and the loose vertex
}

}  // namespace
}  // namespace facerig
