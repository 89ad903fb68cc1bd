#include "facerig/surface_samples.hpp"

#include <cmath>

namespace facerig {

std::vector<Vec3> sample_surface(const Mesh& mesh, const std::vector<char>& mask, int count) {
  std::vector<Vec3> out;
  double total = 0;
  std::vector<double> area(static_cast<size_t>(mesh.triangles.rows()), 0.0);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (!mask[mesh.triangles(t, 0)]) continue;
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
               c = mesh.vertices.row(mesh.triangles(t, 2));
    area[t] = 0.5 * (b - a).cross(c - a).norm();
    total += area[t];
  }
  if (total <= 0 || count <= 0) return out;
  out.reserve(static_cast<size_t>(count) + 16);
  double carry = 0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (area[t] <= 0) continue;
    carry += area[t] / total * count;
    const int n = static_cast<int>(carry);
    carry -= n;
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
               c = mesh.vertices.row(mesh.triangles(t, 2));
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
