#pragma once
// Analytic meshes built in code for the unit tests, plus small helpers
// (transforming a mesh, locating ../shared data). Every builder orients its
// triangles counter-clockwise seen from outside (outward normals), which the
// sign of the mean curvature depends on.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "facerig/mesh.hpp"
#include "facerig/topology.hpp"

namespace facerig::testing {

inline Mesh make_mesh(const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& t) {
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.triangles.resize(static_cast<Eigen::Index>(t.size()), 3);
  for (size_t i = 0; i < t.size(); ++i) m.triangles.row(static_cast<Eigen::Index>(i)) = t[i].transpose();
  return m;
}

inline Vec3 vertex(const Mesh& m, Eigen::Index i) { return m.vertices.row(i).transpose(); }

inline double triangle_area(const Mesh& m, Eigen::Index t) {
  const Vec3 a = vertex(m, m.triangles(t, 0)), b = vertex(m, m.triangles(t, 1)), c = vertex(m, m.triangles(t, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

inline double total_area(const Mesh& m) {
  double s = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) s += triangle_area(m, t);
  return s;
}

// Signed volume (divergence theorem): > 0 when the triangles face outwards.
inline double signed_volume(const Mesh& m) {
  double s = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    s += vertex(m, m.triangles(t, 0)).dot(vertex(m, m.triangles(t, 1)).cross(vertex(m, m.triangles(t, 2)))) / 6.0;
  return s;
}

// Triangles of m whose normal at positions x faces away from (or across)
// its normal at rest: turned over. With a mask, only triangles whose
// corners all lie in it.
inline int turned_over_count(const Mesh& m, const Points& x, const std::vector<char>* mask = nullptr) {
  int n = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const auto c = m.triangles.row(t);
    if (mask && !((*mask)[c[0]] && (*mask)[c[1]] && (*mask)[c[2]])) continue;
    auto normal = [&](const Points& p) {
      return Vec3((p.row(c[1]) - p.row(c[0])).transpose().cross((p.row(c[2]) - p.row(c[0])).transpose()));
    };
    n += normal(m.vertices).dot(normal(x)) <= 0;
  }
  return n;
}

// Triangles with an angle above 90 degrees (Meyer's mixed-area special case).
inline int obtuse_triangle_count(const Mesh& m) {
  int n = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const Vec3 p = vertex(m, m.triangles(t, c)), q = vertex(m, m.triangles(t, (c + 1) % 3)),
                 r = vertex(m, m.triangles(t, (c + 2) % 3));
      if ((q - p).dot(r - p) < 0) { ++n; break; }
    }
  }
  return n;
}

// Icosphere: an icosahedron subdivided `levels` times (1-to-4, midpoints
// pushed onto the sphere). Near-uniform triangles: 10 * 4^levels + 2 vertices.
inline Mesh icosphere(double radius, int levels, const Vec3& centre = Vec3::Zero()) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  for (auto& p : v) p = centre + radius * p;
  return make_mesh(v, f);
}

// UV sphere: two poles and (rings - 1) latitude rings of `segments` vertices.
inline Mesh uv_sphere(double radius, int rings, int segments) {
  std::vector<Vec3> v{{0, 0, radius}};
  for (int i = 1; i < rings; ++i) {
    const double th = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * M_PI * j / segments;
      v.emplace_back(radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph), radius * std::cos(th));
    }
  }
  v.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(v.size()) - 1;
  auto at = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  std::vector<Eigen::Vector3i> f;
  for (int j = 0; j < segments; ++j) {
    f.push_back({0, at(1, j), at(1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i) {
      f.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      f.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
    f.push_back({south, at(rings - 1, j + 1), at(rings - 1, j)});
  }
  return make_mesh(v, f);
}

// Open cylinder about the z axis: `segments` around, `rows` quads along z
// (rows + 1 vertex rings), each quad split into two triangles.
inline Mesh open_cylinder(double radius, double height, int segments, int rows) {
  std::vector<Vec3> v;
  for (int k = 0; k <= rows; ++k)
    for (int i = 0; i < segments; ++i) {
      const double th = 2 * M_PI * i / segments;
      v.emplace_back(radius * std::cos(th), radius * std::sin(th), height * k / rows - 0.5 * height);
    }
  auto at = [&](int i, int k) { return k * segments + (i % segments); };
  std::vector<Eigen::Vector3i> f;
  for (int k = 0; k < rows; ++k)
    for (int i = 0; i < segments; ++i) {
      f.push_back({at(i, k), at(i + 1, k), at(i + 1, k + 1)});
      f.push_back({at(i, k), at(i + 1, k + 1), at(i, k + 1)});
    }
  return make_mesh(v, f);
}

// Height-field grid of n x n vertices over [-half, half]^2, z = height(x, y),
// normals towards +z. Vertex (i, j) (column i along x, row j along y) is i + n j.
template <class F>
Mesh height_grid(int n, double half, F&& height) {
  std::vector<Vec3> v;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -half + 2 * half * i / (n - 1), y = -half + 2 * half * j / (n - 1);
      v.emplace_back(x, y, height(x, y));
    }
  std::vector<Eigen::Vector3i> f;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = i + n * j, b = a + 1, c = a + 1 + n, d = a + n;
      f.push_back({a, b, c});
      f.push_back({a, c, d});
    }
  return make_mesh(v, f);
}

inline Mesh flat_grid(int n, double half) {
  return height_grid(n, half, [](double, double) { return 0.0; });
}

// z = x^2 - y^2: K = -4 and H = 0 at the origin.
inline Mesh saddle(int n, double half) {
  return height_grid(n, half, [](double x, double y) { return x * x - y * y; });
}

// A closed mesh made mostly of obtuse triangles: an icosphere squashed to an
// oblate ellipsoid (axes 1, 1, 0.25). Around the rim the triangles stay
// acute, so the mesh exercises both branches of Meyer's mixed area.
inline Mesh obtuse_ellipsoid(int levels = 2) {
  Mesh m = icosphere(1.0, levels);
  m.vertices.col(2) *= 0.25;
  return m;
}

// A closed triangular bipyramid flattened so every triangle is obtuse at its apex.
inline Mesh flat_bipyramid() {
  std::vector<Vec3> v = {{0, 0, 0.2}, {0, 0, -0.2}};
  for (int i = 0; i < 3; ++i) v.emplace_back(std::cos(2 * M_PI * i / 3), std::sin(2 * M_PI * i / 3), 0);
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < 3; ++i) {
    const int a = 2 + i, b = 2 + (i + 1) % 3;
    f.push_back({0, a, b});
    f.push_back({1, b, a});
  }
  return make_mesh(v, f);
}

// Axis-aligned cube [-half, half]^3, each face an n x n grid of quads. The six
// faces are built separately, so vertices along the cube's edges are
// duplicated (as in a file with split normals) and must be welded.
inline Mesh cube(double half, int n = 1) {
  std::vector<Vec3> v;
  std::vector<Eigen::Vector3i> f;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {+1, -1}) {
      // Face normal sign * e_axis; (u, w) span it with u x w = normal.
      Vec3 normal = Vec3::Zero(), u = Vec3::Zero(), w = Vec3::Zero();
      normal[axis] = sign;
      u[(axis + 1) % 3] = 1;
      w = normal.cross(u);
      const int base = static_cast<int>(v.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
          v.push_back(half * (normal + (2.0 * i / n - 1) * u + (2.0 * j / n - 1) * w));
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int a = base + i + (n + 1) * j, b = a + 1, c = a + 1 + (n + 1), d = a + (n + 1);
          f.push_back({a, b, c});
          f.push_back({a, c, d});
        }
    }
  return make_mesh(v, f);
}

// Two meshes as one (the second's indices shifted).
inline Mesh combine(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.vertices.resize(a.vertices.rows() + b.vertices.rows(), 3);
  m.vertices << a.vertices, b.vertices;
  m.triangles.resize(a.triangles.rows() + b.triangles.rows(), 3);
  m.triangles << a.triangles, (b.triangles.array() + static_cast<int>(a.vertices.rows())).matrix();
  return m;
}

// p -> scale * R p + shift on every vertex.
inline Mesh transformed(const Mesh& in, const Eigen::Matrix3d& R, double scale = 1.0,
                        const Vec3& shift = Vec3::Zero()) {
  Mesh m = in;
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    m.vertices.row(i) = (scale * (R * vertex(in, i)) + shift).transpose();
  return m;
}

inline double angle_degrees(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

// ../shared/data/<relative> beside the source tree, or "" when it is absent.
inline std::string shared_data(const std::string& relative) {
  const std::string path = std::string(FACERIG_SOURCE_DIR) + "/../shared/data/" + relative;
  return std::filesystem::exists(path) ? path : std::string();
}

// The mesh with every vertex moved by Gaussian noise (seeded): sigma is a
// share of its bounding box's diagonal, as a scan's noise would be. Copies
// of a position (UV seams) move as the first of them does, so the surface
// stays closed.
inline Mesh jittered(const Mesh& m, double share, unsigned seed) {
  const Topology t = build_topology(m, default_weld_tolerance(m));
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, share * (m.vertices.colwise().maxCoeff() - m.vertices.colwise().minCoeff()).norm());
  Mesh out = m;
  for (Eigen::Index i = 0; i < out.vertices.rows(); ++i)
    for (int k = 0; k < 3; ++k) out.vertices(i, k) += g(rng);
  for (Eigen::Index i = 0; i < out.vertices.rows(); ++i)
    out.vertices.row(i) = out.vertices.row(t.representative[static_cast<size_t>(i)]);
  return out;
}

}  // namespace facerig::testing
