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

  // Undirected edges (a < b) of the non-degenerate welded triangles,
  // bucketed by their lower end (a counting sort: linear in the mesh), each
  // small bucket sorted so equal edges are adjacent. Multiplicity 1 is an
  // open boundary, more than 2 a non-manifold edge.
  std::vector<int> face_count(n + 1, 0), bucket_start(n + 1, 0);
  auto for_each_edge = [&](auto&& f) {
    for (Eigen::Index t = 0; t < T; ++t) {
      const Eigen::Vector3i w = welded_triangle(mesh, topo, t);
      if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
      for (int c = 0; c < 3; ++c) f(std::min(w[c], w[(c + 1) % 3]), std::max(w[c], w[(c + 1) % 3]), w[c]);
    }
  };
  for_each_edge([&](int a, int, int corner) {
    ++bucket_start[a + 1];
    ++face_count[corner];
  });
  for (int v = 0; v < n; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<int> upper(static_cast<size_t>(bucket_start[n]));
  std::vector<int> fill(bucket_start.begin(), bucket_start.end() - 1);
  for_each_edge([&](int a, int b, int) { upper[fill[a]++] = b; });

  topo.boundary.assign(n, 0);
  std::vector<int> degree(n + 1, 0);
  std::vector<std::pair<int, int>> unique_edges;
  unique_edges.reserve(upper.size() / 2 + 1);
  for (int a = 0; a < n; ++a) {
    const auto first = upper.begin() + bucket_start[a], last = upper.begin() + bucket_start[a + 1];
    std::sort(first, last);
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && *j == *i) ++j;
      const int b = *i;
      if (j - i != 2) topo.boundary[a] = topo.boundary[b] = 1;
      unique_edges.emplace_back(a, b);
      ++degree[a];
      ++degree[b];
      i = j;
    }
  }

  topo.ring_offsets.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) topo.ring_offsets[v + 1] = topo.ring_offsets[v] + degree[v];
  topo.ring.resize(topo.ring_offsets[n]);
  fill.assign(topo.ring_offsets.begin(), topo.ring_offsets.end() - 1);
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

std::vector<int> representatives(const Topology& topo, const std::vector<char>& mask) {
  std::vector<int> out;
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (mask[v] && topo.representative[v] == v) out.push_back(v);
  return out;
}

double median_edge_length(const Mesh& mesh, const Topology& topo, const std::vector<char>& mask) {
  std::vector<double> e;
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (mask[v] && topo.representative[v] == v)
      topo.for_each_neighbour(v, [&](int u) {
        if (u > v && mask[u]) e.push_back((mesh.vertices.row(v) - mesh.vertices.row(u)).norm());
      });
  if (e.empty()) return 0;
  std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

std::vector<int> unwelded_parts(const Mesh& mesh, int* count) {
  const int n = static_cast<int>(mesh.vertices.rows());
  std::vector<int> up(static_cast<size_t>(n));
  std::iota(up.begin(), up.end(), 0);
  auto root = [&](int v) {
    while (up[v] != v) v = up[v] = up[up[v]];
    return v;
  };
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    for (int k = 1; k < 3; ++k) {
      const int a = root(mesh.triangles(t, 0)), b = root(mesh.triangles(t, k));
      if (a != b) up[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> id(static_cast<size_t>(n), -1), part(static_cast<size_t>(n));
  int parts = 0;
  for (int v = 0; v < n; ++v) {
    int& r = id[root(v)];
    if (r < 0) r = parts++;
    part[v] = r;
  }
  if (count) *count = parts;
  return part;
}

}  // namespace facerig
