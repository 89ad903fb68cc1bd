#include "facerig/denoise.hpp"

#include <cmath>

#include "facerig/huge_pages.hpp"

namespace facerig {

int smoothing_rounds(double bending, const NoiseOptions& o) {
  if (!(bending < o.noisy_below)) return 0;
  return static_cast<int>(std::lround(bending < o.very_noisy_below ? o.denoise_rounds_strong : o.denoise_rounds));
}

double bending_correlation(const Mesh& mesh, const Topology& topo, const Points& normals) {
  const int n = topo.vertex_count();
  const Points& x = mesh.vertices;
  Eigen::VectorXd bend = Eigen::VectorXd::Zero(n);
  std::vector<char> used(static_cast<size_t>(n), 0);
  for (int v = 0; v < n; ++v) {
    const int count = topo.ring_offsets[v + 1] - topo.ring_offsets[v];
    if (topo.representative[v] != v || count == 0) continue;
    const Vec3 p = x.row(v).transpose();
    Vec3 offset = Vec3::Zero();
    double edges = 0;
    topo.for_each_neighbour(v, [&](int j) {
      const Vec3 d = x.row(j).transpose() - p;
      offset += d, edges += d.norm();
    });
    if (!(edges > 0)) continue;
    bend[v] = offset.dot(normals.row(v).transpose()) / edges;  // (both sums over the ring: the count cancels)
    used[v] = 1;
  }
  // Pearson's correlation of bend with its neighbours' mean, one pass.
  double count = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int v = 0; v < n; ++v) {
    if (!used[v]) continue;
    double sum = 0;
    int k = 0;
    topo.for_each_neighbour(v, [&](int j) { sum += bend[j], ++k; });
    const double a = bend[v], b = sum / k;
    count += 1, sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
  }
  if (count < 3) return 1;
  const double va = saa - sa * sa / count, vb = sbb - sb * sb / count, cov = sab - sa * sb / count;
  // Bending the same everywhere (a sphere, a plane) is no noise; its spread
  // is round-off.
  const double tiny = 1e-12 * (saa + sbb);
  return va > tiny && vb > tiny ? cov / std::sqrt(va * vb) : 1;
}

Points taubin_smoothed(const Mesh& mesh, const Topology& topo, int rounds) {
  Points x = zeros_on_huge_pages<Points>(mesh.vertices.rows(), 3);
  x = mesh.vertices;
  std::vector<int> moving;  // representatives with neighbours
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (topo.representative[v] == v && topo.ring_offsets[v + 1] > topo.ring_offsets[v]) moving.push_back(v);
  // One buffer for the rings' means, reused by every step (a fresh one a
  // step made the 2.26M-vertex head's smoothing 2.3x slower, in page faults).
  Points mean = zeros_on_huge_pages<Points>(x.rows(), 3);
  for (int r = 0; r < rounds; ++r)
    for (const double step : {0.5, -0.53}) {
      for (int v : moving) {
        Vec3 sum = Vec3::Zero();
        topo.for_each_neighbour(v, [&](int j) { sum += x.row(j).transpose(); });
        mean.row(v) = sum.transpose() / (topo.ring_offsets[v + 1] - topo.ring_offsets[v]);
      }
      for (int v : moving) x.row(v) += step * (mean.row(v) - x.row(v));
    }
  for (int v = 0; v < topo.vertex_count(); ++v) x.row(v) = x.row(topo.representative[v]);
  return x;
}

}  // namespace facerig
