#include "facerig/surface_samples.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>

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

struct Triangle {
  Vec3 centroid;
  uint64_t morton;            // of its centroid in the masked triangles' box
  std::array<int, 3> corner;  // sorted (welded) corner indices: ties, and the layout of its points
  double share;               // its area, then its share of `count`
};

}  // namespace

std::vector<Vec3> sample_surface(const Mesh& mesh, const std::vector<char>& mask, int count,
                                 const std::vector<int>* welded) {
  std::vector<Vec3> out;
  if (count <= 0) return out;
  std::vector<Triangle> tris;
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  double total = 0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (!mask[mesh.triangles(t, 0)]) continue;
    std::array<int, 3> c{mesh.triangles(t, 0), mesh.triangles(t, 1), mesh.triangles(t, 2)};
    const Vec3 a = mesh.vertices.row(c[0]), b = mesh.vertices.row(c[1]), d = mesh.vertices.row(c[2]);
    const double area = 0.5 * (b - a).cross(d - a).norm();
    if (!(area > 0) || !std::isfinite(area)) continue;
    if (welded)  // copies of a vertex (UV seams, a triangle soup) count as one
      for (int& i : c) i = (*welded)[static_cast<size_t>(i)];
    std::sort(c.begin(), c.end());
    tris.push_back({(a + b + d) / 3, 0, c, area});
    total += area;
    lo = lo.cwiseMin(tris.back().centroid);
    hi = hi.cwiseMax(tris.back().centroid);
  }
  if (!(total > 0)) return out;
  // Systematic sampling (each share added to a running carry, a point per
  // whole unit) spreads the points evenly along the order it walks, and the
  // mirror plane and nose search are only as steady as that evenness. The
  // walk follows a Morton curve over the centroids, not the file's order: the
  // points then depend on the surface alone (flipped faces, quads fanned
  // another way, triangles reordered give the same ones), and the stride of
  // a fine mesh cannot fall in step with the file's order (a 1.3M-vertex
  // subdivided scan listed by place inside each parent triangle got its
  // points bunched and was refused with "no nose found").
  const double cells = double(1 << 21) - 1;
  const Vec3 scale = (hi - lo).cwiseMax(Vec3::Constant(1e-300)).cwiseInverse() * cells;
  for (Triangle& tri : tris) {
    const Vec3 q = ((tri.centroid - lo).cwiseProduct(scale)).cwiseMax(0.0).cwiseMin(cells);
    tri.morton = spread_bits(uint64_t(q.x())) | spread_bits(uint64_t(q.y())) << 1 | spread_bits(uint64_t(q.z())) << 2;
    tri.share /= total / count;
  }
  std::sort(tris.begin(), tris.end(), [](const Triangle& x, const Triangle& y) {
    return std::tie(x.morton, x.corner) < std::tie(y.morton, y.corner);
  });
  out.reserve(static_cast<size_t>(count) + 16);
  double carry = 0;
  for (const Triangle& tri : tris) {
    carry += tri.share;
    const int n = static_cast<int>(carry);
    carry -= n;
    const Vec3 a = mesh.vertices.row(tri.corner[0]), b = mesh.vertices.row(tri.corner[1]),
               d = mesh.vertices.row(tri.corner[2]);
    for (int i = 0; i < n; ++i) {
      // Golden-ratio sequence folded into the triangle: even, repeatable.
      double u = std::fmod((i + 0.5) / n, 1.0), v = std::fmod(0.5 + i * 0.6180339887498949, 1.0);
      if (u + v > 1) { u = 1 - u; v = 1 - v; }
      out.push_back(a + u * (b - a) + v * (d - a));
    }
  }
  return out;
}

}  // namespace facerig
