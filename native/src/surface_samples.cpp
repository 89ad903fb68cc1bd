#include "facerig/surface_samples.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "facerig/huge_pages.hpp"
#include "facerig/radix_sort.hpp"

namespace facerig {
namespace {

// Spreads the low 21 bits of x three bits apart (Morton interleaving).
uint64_t spread_bits(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

Vec3 centroid(const Mesh& mesh, Eigen::Index t) {
  return (mesh.vertices.row(mesh.triangles(t, 0)) + mesh.vertices.row(mesh.triangles(t, 1)) +
          mesh.vertices.row(mesh.triangles(t, 2))).transpose() / 3;
}

// The triangles in the order of a Morton curve over their centroids, ties in
// the given order. Each triangle is one 64-bit word, the curve's key above
// its index in `tris`, so the sort moves 8 bytes a triangle (on a
// million-vertex head the sort and its memory were a tenth of detection);
// the key keeps 21 bits an axis when there is room, 14 on a million-vertex
// head (16384 cells across it), 11 at the most triangles an index holds.
// It only runs on meshes of over 96k triangles.
std::vector<int> morton_order(const Mesh& mesh, std::vector<int> tris) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (int t : tris) {
    const Vec3 c = centroid(mesh, t);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  int index_bits = 1;
  while ((uint64_t(1) << index_bits) < tris.size()) ++index_bits;
  const int axis_bits = std::min(21, (64 - index_bits) / 3);
  const double cells = double(uint64_t(1) << axis_bits) - 1;
  const Vec3 scale = (hi - lo).cwiseMax(Vec3::Constant(1e-300)).cwiseInverse() * cells;
  std::vector<uint64_t> keyed;
  assign_on_huge_pages(keyed, tris.size(), uint64_t(0));
  for (size_t k = 0; k < tris.size(); ++k) {
    const Vec3 q = ((centroid(mesh, tris[k]) - lo).cwiseProduct(scale)).cwiseMax(0.0).cwiseMin(cells);
    const uint64_t key = spread_bits(uint64_t(q.x())) | spread_bits(uint64_t(q.y())) << 1 | spread_bits(uint64_t(q.z())) << 2;
    keyed[k] = key << index_bits | k;
  }
  radix_sort(keyed, [](uint64_t k) { return k; });
  const uint64_t mask = (uint64_t(1) << index_bits) - 1;
  std::vector<int> out(tris.size());
  for (size_t k = 0; k < keyed.size(); ++k) out[k] = tris[keyed[k] & mask];
  return out;
}

}  // namespace

std::vector<Vec3> sample_surface(const Mesh& mesh, const std::vector<char>& mask, int count,
                                 const std::vector<signed char>* winding) {
  std::vector<Vec3> out;
  if (count <= 0) return out;
  std::vector<int> tris;
  tris.reserve(static_cast<size_t>(mesh.triangles.rows()));
  advise_huge_pages(tris.data(), tris.capacity() * sizeof(int));
  std::vector<double> area;
  assign_on_huge_pages(area, static_cast<size_t>(mesh.triangles.rows()), 0.0);
  double total = 0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (!mask[mesh.triangles(t, 0)] || (winding && !(*winding)[t])) continue;
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
               c = mesh.vertices.row(mesh.triangles(t, 2));
    area[t] = 0.5 * (b - a).cross(c - a).norm();
    if (!(area[t] > 0) || !std::isfinite(area[t])) continue;
    total += area[t];
    tris.push_back(static_cast<int>(t));
  }
  if (!(total > 0)) return out;
  // Systematic sampling: each share added to a running carry, a point per
  // whole unit, so the points spread evenly along the walk; the mirror plane
  // and nose search are only as steady as that evenness. The walk follows
  // the file's order, which is spatially coherent in the files we know and
  // which the detector's constants were chosen with (a Morton walk instead
  // was as accurate on average but turned one unseen head's front by 19
  // degrees onto its lips). Only where triangles are far finer than the
  // points (each getting under an eighth of one) does the walk follow a
  // Morton curve: there a stride in step with the file's order bunched the
  // points (a 1.3M-vertex subdivided scan listed by place inside each
  // parent triangle was refused with "no nose found").
  if (tris.size() > 8 * static_cast<size_t>(count)) tris = morton_order(mesh, std::move(tris));
  out.reserve(static_cast<size_t>(count) + 16);
  double carry = 0;
  for (int t : tris) {
    carry += area[t] / total * count;
    const int n = static_cast<int>(carry);
    carry -= n;
    if (n == 0) continue;  // most triangles of a dense mesh: their corners are not read
    // A face wound against its neighbours (Topology::winding) is laid out
    // as if wound with them, so a flipped face gives the points it gives unflipped.
    const bool flipped = winding && (*winding)[t] < 0;
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, flipped ? 2 : 1)),
               c = mesh.vertices.row(mesh.triangles(t, flipped ? 1 : 2));
    for (int k = 0; k < n; ++k) {
      // Golden-ratio sequence folded into the triangle: even, repeatable.
      double u = std::fmod((k + 0.5) / n, 1.0), v = std::fmod(0.5 + k * 0.6180339887498949, 1.0);
      if (u + v > 1) { u = 1 - u; v = 1 - v; }
      out.push_back(a + u * (b - a) + v * (c - a));
    }
  }
  return out;
}

}  // namespace facerig
