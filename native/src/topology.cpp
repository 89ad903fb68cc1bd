#include "facerig/topology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include "facerig/huge_pages.hpp"
#include "facerig/radix_sort.hpp"

namespace facerig {
namespace {

// Vertices whose positions round to the same point on a grid of cell
// `tolerance` become one. Sorting a 64-bit hash of the rounded positions (with
// the index, so equals stay in index order) puts copies side by side at half
// the memory of sorting the positions themselves; equal hashes are then told
// apart by their positions. (Two copies straddling a cell border stay apart;
// at the default tolerance, 1e-7 of the mesh's size, only exact copies are at
// stake.)
std::vector<int> weld(const Points& V, double tolerance) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> rep(n);
  std::iota(rep.begin(), rep.end(), 0);
  if (tolerance <= 0) return rep;
  auto rounded = [&](int i) {
    return std::array<long long, 3>{std::llround(V(i, 0) / tolerance), std::llround(V(i, 1) / tolerance),
                                    std::llround(V(i, 2) / tolerance)};
  };
  std::vector<std::pair<uint64_t, int>> key;
  assign_on_huge_pages(key, static_cast<size_t>(n), {});
  for (int i = 0; i < n; ++i) {
    const auto r = rounded(i);
    uint64_t h = 0;
    for (long long c : r) h = (h ^ static_cast<uint64_t>(c)) * 0x9e3779b97f4a7c15ull, h ^= h >> 29;
    key[i] = {h, i};
  }
  radix_sort(key, [](const auto& k) { return k.first; });  // stable: equal hashes stay in index order
  // Within a run of equal hashes, each vertex joins the first (lowest index)
  // vertex of the run at its position.
  std::vector<std::pair<std::array<long long, 3>, int>> seen;
  for (int i = 0; i < n;) {
    int j = i + 1;
    while (j < n && key[j].first == key[i].first) ++j;
    seen.clear();
    for (int k = i; j - i > 1 && k < j; ++k) {
      const int v = key[k].second;
      const auto r = rounded(v);
      const auto same = std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == r; });
      if (same == seen.end()) seen.emplace_back(r, v);
      else rep[v] = same->second;
    }
    i = j;
  }
  return rep;
}

int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

// The triangle's welded corners, sorted.
std::array<int, 3> sorted_corners(const Mesh& mesh, const std::vector<int>& rep, Eigen::Index t) {
  const int a = rep[mesh.triangles(t, 0)], b = rep[mesh.triangles(t, 1)], c = rep[mesh.triangles(t, 2)];
  // Three compare-exchanges: std::sort on three was a tenth of this file's time.
  const int lo = std::min(a, b), hi = std::max(a, b);
  return {std::min(lo, c), std::max(lo, std::min(hi, c)), std::max(hi, c)};
}

// 1 for the triangles that count, 0 for those left out (Topology::winding):
// a corner repeated after welding; no area (collinear corners: a sliver's
// normal points anywhere and its cotangent weights blow up, which swamps the
// curvature of its neighbours); the same welded corners as an earlier
// triangle, however wound (a doubled face would make its edges look
// non-manifold, i.e. open, and count its angles twice).
std::vector<signed char> counted_triangles(const Mesh& mesh, const std::vector<int>& rep) {
  const Eigen::Index T = mesh.triangles.rows();
  const int n = static_cast<int>(mesh.vertices.rows());
  std::vector<signed char> counted(static_cast<size_t>(T), 1);
  std::vector<int> start(static_cast<size_t>(n) + 1, 0);
  for (Eigen::Index t = 0; t < T; ++t) {
    const std::array<int, 3> c = sorted_corners(mesh, rep, t);
    const Vec3 p0 = mesh.vertices.row(mesh.triangles(t, 0)), p1 = mesh.vertices.row(mesh.triangles(t, 1)),
               p2 = mesh.vertices.row(mesh.triangles(t, 2));
    const double edge = std::sqrt(std::max({(p1 - p0).squaredNorm(), (p2 - p0).squaredNorm(), (p2 - p1).squaredNorm()}));
    const double magnitude = std::max({p0.cwiseAbs().maxCoeff(), p1.cwiseAbs().maxCoeff(), p2.cwiseAbs().maxCoeff()});
    // No area: the height over its longest edge is below what rounding
    // leaves of a corner placed on that edge. 1e-10 of the edge covers doubles;
    // 1e-6 of the coordinates' size covers files written in single
    // precision (Blender keeps floats: a midpoint lands about 1e-7 of its
    // coordinates off its edge, and such slivers counted as triangles moved
    // an eye corner by 13 % IOD). Either is far below any real triangle.
    const double height = edge > 0 ? (p1 - p0).cross(p2 - p0).norm() / edge : 0.0;
    if (c[0] == c[1] || c[1] == c[2] || !(height > std::max(1e-10 * edge, 1e-6 * magnitude))) counted[t] = 0;
    else ++start[static_cast<size_t>(c[0]) + 1];
  }
  // Duplicates: bucketed by their lowest corner (a counting sort), each
  // small bucket sorted by the other two; the first of equals is kept. The
  // sorted corners are found again rather than kept (12 bytes a triangle).
  for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> order;
  assign_on_huge_pages(order, static_cast<size_t>(start[n]), 0);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index t = 0; t < T; ++t)
    if (counted[t]) order[fill[sorted_corners(mesh, rep, t)[0]]++] = static_cast<int>(t);
  std::vector<std::pair<long long, int>> bucket;  // (other two corners, triangle)
  for (int v = 0; v < n; ++v) {
    if (start[v + 1] - start[v] < 2) continue;
    bucket.clear();
    for (int k = start[v]; k < start[v + 1]; ++k) {
      const std::array<int, 3> c = sorted_corners(mesh, rep, order[k]);
      bucket.emplace_back(static_cast<long long>(c[1]) * n + c[2], order[k]);
    }
    std::sort(bucket.begin(), bucket.end());
    for (size_t i = 1; i < bucket.size(); ++i)
      if (bucket[i].first == bucket[i - 1].first) counted[bucket[i].second] = 0;
  }
  return counted;
}

// Union-find that also keeps, for each triangle, whether it is wound the
// other way from its root (parity), so that patches can be made consistent.
class WindingSets {
 public:
  explicit WindingSets(size_t count) : parent_(count), flip_(count, 0) { std::iota(parent_.begin(), parent_.end(), 0); }
  // The root of t and t's parity relative to it (the path is compressed).
  std::pair<int, char> find(int t) {
    int root = t;
    char parity = 0;
    while (parent_[root] != root) {
      parity ^= flip_[root];
      root = parent_[root];
    }
    const char result = parity;
    while (parent_[t] != t) {
      const int next = parent_[t];
      const char own = flip_[t];
      parent_[t] = root;
      flip_[t] = parity;
      parity ^= own;
      t = next;
    }
    return {root, result};
  }
  // a and b must differ in winding when `differ`; a contradiction (a Moebius
  // strip, or a fold through a non-manifold region) keeps what was there.
  void join(int a, int b, bool differ) {
    const auto [ra, pa] = find(a);
    const auto [rb, pb] = find(b);
    if (ra == rb) return;
    parent_[ra] = rb;
    flip_[ra] = static_cast<char>(pa ^ pb ^ (differ ? 1 : 0));
  }

 private:
  std::vector<int> parent_;
  std::vector<char> flip_;
};

}  // namespace

double default_weld_tolerance(const Mesh& mesh) {
  // Over the vertices the triangles use: a stray loose vertex far away (a
  // modelling leftover at 1e30) would otherwise set a tolerance that welds
  // the whole head into one point ("too small to be a head (1 vertices)").
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.triangles(t, c);
      if (v < 0 || v >= mesh.vertices.rows()) continue;
      lo = lo.cwiseMin(mesh.vertices.row(v).transpose());
      hi = hi.cwiseMax(mesh.vertices.row(v).transpose());
    }
  if (!(lo.array() <= hi.array()).all()) return 0.0;  // no triangles: nothing to weld across
  return 1e-7 * (hi - lo).norm();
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
  topo.winding = counted_triangles(mesh, topo.representative);

  // Undirected edges (a < b) of the counted welded triangles, bucketed by
  // their lower end (a counting sort: linear in the mesh), each small bucket
  // sorted so equal edges are adjacent; each entry also holds its triangle
  // and whether that runs from a to b. Multiplicity 1 is an open boundary,
  // more than 2 a non-manifold edge.
  std::vector<int> face_count(n + 1, 0), bucket_start(n + 1, 0);
  auto for_each_edge = [&](auto&& f) {
    for (Eigen::Index t = 0; t < T; ++t) {
      if (!topo.winding[t]) continue;
      const Eigen::Vector3i w = welded_triangle(mesh, topo, t);
      for (int c = 0; c < 3; ++c) {
        const int a = std::min(w[c], w[(c + 1) % 3]), b = std::max(w[c], w[(c + 1) % 3]);
        f(a, b, w[c], static_cast<int>(2 * t + (w[c] == a ? 1 : 0)));
      }
    }
  };
  for_each_edge([&](int a, int, int corner, int) {
    ++bucket_start[a + 1];
    ++face_count[corner];
  });
  for (int v = 0; v < n; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<std::pair<int, int>> upper;  // (b, 2 t + runs a -> b)
  assign_on_huge_pages(upper, static_cast<size_t>(bucket_start[n]), {});
  std::vector<int> fill(bucket_start.begin(), bucket_start.end() - 1);
  for_each_edge([&](int a, int b, int, int side) { upper[fill[a]++] = {b, side}; });

  topo.boundary.assign(n, 0);
  std::vector<int> degree(n + 1, 0);
  // A manifold edge whose two triangles run along it the same way joins
  // triangles wound oppositely (flipped faces, or a fold: see below).
  bool flipped_faces = false;
  auto same_way = [](const auto& e) { return (e->second & 1) == ((e + 1)->second & 1); };
  for (int a = 0; a < n; ++a) {
    const auto first = upper.begin() + bucket_start[a], last = upper.begin() + bucket_start[a + 1];
    std::sort(first, last);
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && j->first == i->first) ++j;
      const int b = i->first;
      if (j - i != 2) topo.boundary[a] = topo.boundary[b] = 1;
      else flipped_faces = flipped_faces || same_way(i);
      ++degree[a];
      ++degree[b];
      i = j;
    }
  }
  // Only when there are such edges (most files are wound consistently, and
  // this pass costs). Patches are first grown across the edges whose
  // windings agree. Two patches that meet along same-way edges are wound
  // oppositely when the normals across those edges, as stored, point apart
  // by more than 135 degrees on average: turned round, the surface would
  // bend there by under 45 degrees, as a surface with some faces flipped
  // does. Otherwise the surface folds there (the ICT heads' eye occlusion
  // strips lie in layers that the file winds alike) and both keep the
  // file's winding. Each patch finally keeps the winding most of its
  // triangles have, so a mesh wound consistently keeps its own (inside-out
  // stays inside-out).
  if (flipped_faces) {
    auto unit_normal = [&](int t) {
      const Vec3 p0 = mesh.vertices.row(mesh.triangles(t, 0)), p1 = mesh.vertices.row(mesh.triangles(t, 1)),
                 p2 = mesh.vertices.row(mesh.triangles(t, 2));
      return Vec3((p1 - p0).cross(p2 - p0).normalized());
    };
    WindingSets sets(static_cast<size_t>(T));
    std::vector<std::pair<int, int>> crossings;  // same-way edges: their two triangles
    for (int a = 0; a < n; ++a) {
      const auto first = upper.begin() + bucket_start[a], last = upper.begin() + bucket_start[a + 1];
      for (auto i = first; i != last;) {
        auto j = i;
        while (j != last && j->first == i->first) ++j;
        if (j - i == 2) {
          if (same_way(i)) crossings.emplace_back(i->second / 2, (i + 1)->second / 2);
          else sets.join(i->second / 2, (i + 1)->second / 2, false);
        }
        i = j;
      }
    }
    struct Vote {
      int a, b;       // two patches (their roots), a < b
      double cosine;  // summed over the edges between them
      int edges;
    };
    std::vector<Vote> votes;
    votes.reserve(crossings.size());
    for (const auto& [s, t] : crossings) {
      const int ra = sets.find(s).first, rb = sets.find(t).first;
      if (ra != rb) votes.push_back({std::min(ra, rb), std::max(ra, rb), unit_normal(s).dot(unit_normal(t)), 1});
    }
    std::sort(votes.begin(), votes.end(), [](const Vote& x, const Vote& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
    std::vector<Vote> summed;
    for (const Vote& v : votes)
      if (!summed.empty() && summed.back().a == v.a && summed.back().b == v.b) {
        summed.back().cosine += v.cosine;
        ++summed.back().edges;
      } else {
        summed.push_back(v);
      }
    // The clearest evidence first: a later, weaker one that contradicts it is ignored.
    std::sort(summed.begin(), summed.end(), [](const Vote& x, const Vote& y) { return x.cosine < y.cosine; });
    const double kFlippedCosine = -0.7071;  // cos 135 degrees
    for (const Vote& v : summed)
      if (v.cosine < kFlippedCosine * v.edges) sets.join(v.a, v.b, true);
    std::vector<int> majority(static_cast<size_t>(T), 0);
    for (Eigen::Index t = 0; t < T; ++t)
      if (topo.winding[t]) {
        const auto [root, flipped] = sets.find(static_cast<int>(t));
        majority[root] += flipped ? -1 : 1;
      }
    for (Eigen::Index t = 0; t < T; ++t)
      if (topo.winding[t]) {
        const auto [root, flipped] = sets.find(static_cast<int>(t));
        topo.winding[t] = (flipped != 0) != (majority[root] < 0) ? -1 : 1;
      }
  }
  // One-rings (sorted) and connected parts, from the sorted buckets: each
  // edge a < b once, from its lower end.
  topo.ring_offsets.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) topo.ring_offsets[v + 1] = topo.ring_offsets[v] + degree[v];
  degree = {};
  assign_on_huge_pages(topo.ring, static_cast<size_t>(topo.ring_offsets[n]), 0);
  fill.assign(topo.ring_offsets.begin(), topo.ring_offsets.end() - 1);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int a = 0; a < n; ++a)
    for (int k = bucket_start[a]; k < bucket_start[a + 1]; ++k) {
      const int b = upper[k].first;
      if (k > bucket_start[a] && upper[k - 1].first == b) continue;
      topo.ring[fill[a]++] = b;
      topo.ring[fill[b]++] = a;
      // Under the lower root: trees stay shallow when a runs upwards.
      const int ra = find_root(parent, a), rb = find_root(parent, b);
      parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  upper = {};

  topo.face_offsets.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) topo.face_offsets[v + 1] = topo.face_offsets[v] + face_count[v];
  assign_on_huge_pages(topo.faces, static_cast<size_t>(topo.face_offsets[n]), 0);
  fill.assign(topo.face_offsets.begin(), topo.face_offsets.end() - 1);
  for (Eigen::Index t = 0; t < T; ++t) {
    if (!topo.winding[t]) continue;
    const Eigen::Vector3i f = welded_triangle(mesh, topo, t);
    for (int c = 0; c < 3; ++c) topo.faces[fill[f[c]]++] = static_cast<int>(t);
  }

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
  auto kept = [&](int v) { return mask[v] && topo.representative[v] == v; };
  int count = 0;
  for (int v = 0; v < topo.vertex_count(); ++v) count += kept(v);
  std::vector<int> out;
  out.reserve(static_cast<size_t>(count));
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (kept(v)) out.push_back(v);
  return out;
}

double median_edge_length(const Mesh& mesh, const Topology& topo, const std::vector<char>& mask) {
  // (squared: the median of the squares is the square of the median, and
  // one root is cheaper than one an edge)
  std::vector<double> e2;
  e2.reserve(topo.ring.size() / 2);
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (mask[v] && topo.representative[v] == v)
      topo.for_each_neighbour(v, [&](int u) {
        if (u > v && mask[u]) e2.push_back((mesh.vertices.row(v) - mesh.vertices.row(u)).squaredNorm());
      });
  if (e2.empty()) return 0;
  std::nth_element(e2.begin(), e2.begin() + static_cast<long>(e2.size() / 2), e2.end());
  return std::sqrt(e2[e2.size() / 2]);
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
