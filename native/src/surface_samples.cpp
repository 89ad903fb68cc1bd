#include "facerig/surface_samples.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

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

// The triangles in the order of a Morton curve over their centroids.
std::vector<Eigen::Index> morton_order(const Mesh& mesh, std::vector<Eigen::Index> tris) {
  std::vector<Vec3> centroid(tris.size());
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (size_t k = 0; k < tris.size(); ++k) {
    const Eigen::Index t = tris[k];
    centroid[k] = (mesh.vertices.row(mesh.triangles(t, 0)) + mesh.vertices.row(mesh.triangles(t, 1)) +
                   mesh.vertices.row(mesh.triangles(t, 2))).transpose() / 3;
    lo = lo.cwiseMin(centroid[k]);
    hi = hi.cwiseMax(centroid[k]);
  }
  const double cells = double(1 << 21) - 1;
  const Vec3 scale = (hi - lo).cwiseMax(Vec3::Constant(1e-300)).cwiseInverse() * cells;
  std::vector<std::pair<uint64_t, Eigen::Index>> keyed;
  keyed.reserve(tris.size());
  for (size_t k = 0; k < tris.size(); ++k) {
    const Vec3 q = ((centroid[k] - lo).cwiseProduct(scale)).cwiseMax(0.0).cwiseMin(cells);
    keyed.emplace_back(spread_bits(uint64_t(q.x())) | spread_bits(uint64_t(q.y())) << 1 |
                           spread_bits(uint64_t(q.z())) << 2, tris[k]);
  }
  std::sort(keyed.begin(), keyed.end());
  for (size_t k = 0; k < keyed.size(); ++k) tris[k] = keyed[k].second;
  return tris;
}

}  // namespace

std::vector<Vec3> sample_surface(const Mesh& mesh, const std::vector<char>& mask, int count,
                                 const std::vector<signed char>* winding) {
  std::vector<Vec3> out;
  if (count <= 0) return out;
  std::vector<Eigen::Index> tris;
  std::vector<double> area(static_cast<size_t>(mesh.triangles.rows()), 0.0);
  double total = 0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (!mask[mesh.triangles(t, 0)] || (winding && !(*winding)[t])) continue;
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
               c = mesh.vertices.row(mesh.triangles(t, 2));
    area[t] = 0.5 * (b - a).cross(c - a).norm();
    if (!(area[t] > 0) || !std::isfinite(area[t])) continue;
    total += area[t];
    tris.push_back(t);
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
  for (Eigen::Index t : tris) {
    carry += area[t] / total * count;
    const int n = static_cast<int>(carry);
    carry -= n;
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
