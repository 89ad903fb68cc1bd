#include "facerig/topology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace facerig {
namespace {

// Vertices whose positions round to the same point on a grid of cell
// `tolerance` become one: sorting the rounded positions puts copies side by
// side. (Two copies straddling a cell border stay apart; at the default
// tolerance, 1e-7 of the mesh's size, only exact copies are at stake.)
std::vector<int> weld(const Points& V, double tolerance) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> rep(n);
  std::iota(rep.begin(), rep.end(), 0);
  if (tolerance <= 0) return rep;
  std::vector<std::array<long long, 3>> key(n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) key[i][k] = std::llround(V(i, k) / tolerance);
  std::vector<int> order(rep);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
  for (int i = 1; i < n; ++i)
    if (key[order[i]] == key[order[i - 1]]) rep[order[i]] = rep[order[i - 1]];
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
