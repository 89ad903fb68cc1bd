#include "facerig/topology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace facerig {
namespace {

struct CellHash {
  size_t operator()(const std::array<long long, 3>& c) const {
    return static_cast<size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
  }
};

// Snap to a grid of cell `tolerance` and merge vertices that share a cell or
// sit within tolerance in a neighbouring one.
std::vector<int> weld(const Points& V, double tolerance) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> rep(n);
  std::iota(rep.begin(), rep.end(), 0);
  if (tolerance <= 0) return rep;
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> cells;
  cells.reserve(static_cast<size_t>(n));
  auto cell_of = [&](int i) {
    return std::array<long long, 3>{std::llround(V(i, 0) / tolerance), std::llround(V(i, 1) / tolerance),
                                    std::llround(V(i, 2) / tolerance)};
  };
  for (int i = 0; i < n; ++i) {
    const auto c = cell_of(i);
    int found = -1;
    for (long long dx = -1; dx <= 1 && found < 0; ++dx)
      for (long long dy = -1; dy <= 1 && found < 0; ++dy)
        for (long long dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (int j : it->second)
            if ((V.row(i) - V.row(j)).squaredNorm() <= tolerance * tolerance) { found = j; break; }
        }
    if (found >= 0) rep[i] = found;
    else cells[c].push_back(i);
  }
  return rep;
}

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

}  // namespace

double default_weld_tolerance(const Mesh& mesh) {
  const Vec3 extent = (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).transpose();
  return 1e-7 * extent.norm();
}

Eigen::Vector3i welded_triangle(const Mesh& mesh, const Topology& topo, Eigen::Index t) {
  return {topo.representative[mesh.triangles(t, 0)], topo.representative[mesh.triangles(t, 1)],
          topo.representative[mesh.triangles(t, 2)]};
}

Topology build_topology(const Mesh& mesh, double weld_tolerance) {
  Topology topo;
  const int n = static_cast<int>(mesh.vertices.rows());
  const Eigen::Index T = mesh.triangles.rows();
  topo.representative = weld(mesh.vertices, weld_tolerance);

  // Undirected edges of non-degenerate welded triangles, sorted so equal
  // edges are adjacent: multiplicity 1 is an open boundary, >2 non-manifold.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(3 * T));
  std::vector<int> face_count(n + 1, 0);
  for (Eigen::Index t = 0; t < T; ++t) {
    const Eigen::Vector3i f = welded_triangle(mesh, topo, t);
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
    for (int c = 0; c < 3; ++c) {
      const int a = f[c], b = f[(c + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
      ++face_count[f[c]];
    }
  }
  std::sort(edges.begin(), edges.end());

  topo.boundary.assign(n, 0);
  std::vector<int> degree(n + 1, 0);
  std::vector<std::pair<int, int>> unique_edges;
  unique_edges.reserve(edges.size() / 2 + 1);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const auto [a, b] = edges[i];
    if (j - i != 2) topo.boundary[a] = topo.boundary[b] = 1;
    unique_edges.push_back(edges[i]);
    ++degree[a];
    ++degree[b];
    i = j;
  }

  topo.ring_offsets.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) topo.ring_offsets[v + 1] = topo.ring_offsets[v] + degree[v];
  topo.ring.resize(topo.ring_offsets[n]);
  std::vector<int> fill(topo.ring_offsets.begin(), topo.ring_offsets.end() - 1);
  for (const auto& [a, b] : unique_edges) {
    topo.ring[fill[a]++] = b;
    topo.ring[fill[b]++] = a;
  }

  topo.face_offsets.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) topo.face_offsets[v + 1] = topo.face_offsets[v] + face_count[v];
  topo.faces.resize(topo.face_offsets[n]);
  fill.assign(topo.face_offsets.begin(), topo.face_offsets.end() - 1);
  for (Eigen::Index t = 0; t < T; ++t) {
    const Eigen::Vector3i f = welded_triangle(mesh, topo, t);
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
    for (int c = 0; c < 3; ++c) topo.faces[fill[f[c]]++] = static_cast<int>(t);
  }

  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [a, b] : unique_edges) parent[find_root(parent, a)] = find_root(parent, b);
  std::vector<int> label(n, -1);
  topo.part.assign(n, 0);
  for (int v = 0; v < n; ++v) {
    const int root = find_root(parent, topo.representative[v]);
    if (label[root] < 0) label[root] = topo.part_count++;
    topo.part[v] = label[root];
  }
  return topo;
}

std::vector<char> closed_parts(const Topology& topo) {
  std::vector<char> closed(static_cast<size_t>(topo.part_count), 1);
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (topo.boundary[topo.representative[v]]) closed[topo.part[v]] = 0;
  return closed;
}

std::vector<double> part_areas(const Mesh& mesh, const Topology& topo) {
  std::vector<double> area(topo.part_count, 0.0);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
               c = mesh.vertices.row(mesh.triangles(t, 2));
    area[topo.part[mesh.triangles(t, 0)]] += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

}  // namespace facerig
