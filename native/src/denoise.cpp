#include "facerig/denoise.hpp"

#include <cmath>

namespace facerig {
namespace {

// Offset of each representative from its one-ring's mean: (mean - x).
Points umbrella(const Points& x, const Topology& topo) {
  Points out = Points::Zero(x.rows(), 3);
  for (int v = 0; v < topo.vertex_count(); ++v) {
    const int count = topo.ring_offsets[v + 1] - topo.ring_offsets[v];
    if (topo.representative[v] != v || count == 0) continue;
    Vec3 sum = Vec3::Zero();
    topo.for_each_neighbour(v, [&](int j) { sum += x.row(j).transpose(); });
    out.row(v) = (sum / count).transpose() - x.row(v);
  }
  return out;
}

}  // namespace

double bending_correlation(const Mesh& mesh, const Topology& topo, const Points& normals) {
  const int n = topo.vertex_count();
  const Points& x = mesh.vertices;
  const Points offset = umbrella(x, topo);
  Eigen::VectorXd bend = Eigen::VectorXd::Zero(n);
  std::vector<char> used(static_cast<size_t>(n), 0);
  for (int v = 0; v < n; ++v) {
    if (topo.representative[v] != v || topo.ring_offsets[v + 1] == topo.ring_offsets[v]) continue;
    double edges = 0;
    topo.for_each_neighbour(v, [&](int j) { edges += (x.row(j) - x.row(v)).norm(); });
    const double mean_edge = edges / (topo.ring_offsets[v + 1] - topo.ring_offsets[v]);
    if (!(mean_edge > 0)) continue;
    bend[v] = offset.row(v).dot(normals.row(v)) / mean_edge;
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
  Points x = mesh.vertices;
  for (int r = 0; r < rounds; ++r)
    for (const double step : {0.5, -0.53}) x += step * umbrella(x, topo);
  for (int v = 0; v < topo.vertex_count(); ++v) x.row(v) = x.row(topo.representative[v]);
  return x;
}

}  // namespace facerig
