#include "facerig/symmetry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "facerig/spatial_grid.hpp"

namespace facerig {
namespace {

Vec3 reflect(const Vec3& p, const MirrorPlane& m) { return p - 2.0 * (p - m.point).dot(m.normal) * m.normal; }

// Mean distance from each mirrored sample to its nearest sample, capped so a
// missing part (an open neck, one ear hidden in hair) cannot dominate.
double mirror_error(const std::vector<Vec3>& pts, const SpatialGrid& grid, const MirrorPlane& m, double cap) {
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < pts.size(); ++i, ++count) {
    const Vec3 q = reflect(pts[i], m);
    const int j = grid.nearest(q, cap);
    sum += j < 0 ? cap : (grid.point(j) - q).norm();
  }
  return count ? sum / double(count) : cap;
}

// Fibonacci points on the half sphere z >= 0 (a normal and its negation are the same plane).
std::vector<Vec3> hemisphere(int n) {
  std::vector<Vec3> dirs;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    dirs.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return dirs;
}

MirrorPlane refine(const std::vector<Vec3>& pts, const SpatialGrid& grid, MirrorPlane m, double cap) {
  std::vector<double> dist;
  for (int iter = 0; iter < 12; ++iter) {
    std::vector<std::pair<Vec3, Vec3>> pairs;
    dist.clear();
    for (const Vec3& p : pts) {
      const int j = grid.nearest(reflect(p, m), cap);
      if (j < 0) continue;
      pairs.emplace_back(p, grid.point(j));
      dist.push_back((grid.point(j) - reflect(p, m)).norm());
    }
    if (pairs.size() < 8) break;
    std::vector<double> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double keep = 2.5 * sorted[sorted.size() / 2] + 1e-12;
    // p and its partner q are mirror images: q - p lies along the normal and
    // their midpoint on the plane.
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    Vec3 mid = Vec3::Zero();
    int used = 0;
    for (size_t k = 0; k < pairs.size(); ++k) {
      if (dist[k] > keep) continue;
      const Vec3 d = pairs[k].second - pairs[k].first;
      scatter += d * d.transpose();
      mid += 0.5 * (pairs[k].first + pairs[k].second);
      ++used;
    }
    if (used < 8) break;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    Vec3 n = eig.eigenvectors().col(2);
    if (n.dot(m.normal) < 0) n = -n;
    const bool settled = n.dot(m.normal) > 1 - 1e-7;  // within 0.03 degrees
    m.normal = n;
    m.point = mid / used;
    if (settled) break;
  }
  return m;
}

// k of the points, picked by a fixed-seed shuffle: a stride could fall in
// step with the input's own order (points listed in mirror pairs, say) and
// keep only one side.
std::vector<Vec3> subsample(const std::vector<Vec3>& pts, size_t k) {
  if (pts.size() <= k) return pts;
  std::vector<size_t> order(pts.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(12345);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<Vec3> out;
  out.reserve(k);
  for (size_t i = 0; i < k; ++i) out.push_back(pts[order[i]]);
  return out;
}

}  // namespace

MirrorPlane find_mirror_plane(const std::vector<Vec3>& pts) {
  MirrorPlane best;
  if (pts.size() < 4) return best;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : pts) centre += p;
  centre /= double(pts.size());
  double rms = 0;
  for (const Vec3& p : pts) rms += (p - centre).squaredNorm();
  rms = std::sqrt(rms / double(pts.size()));
  if (rms <= 0) return best;

  // Each grid answers nearest-point queries within about one cell, always
  // against all the points: against a sparse copy, sampling noise would
  // hide how much better the true plane mirrors than a near-symmetry does.
  // Only the mirrored sources are few.
  // The coarse cap tolerates a candidate some 6 degrees off the true plane
  // (the candidates below are 13 degrees apart); the fine one is tight.
  const double coarse_cap = 0.1 * rms, fine_cap = 0.04 * rms;
  const SpatialGrid coarse(pts, coarse_cap), fine(pts, fine_cap);
  const std::vector<Vec3> score_sources = subsample(pts, 200), refine_sources = subsample(pts, 500),
                          fine_sources = subsample(pts, 1500);

  // Coarse: a sphere of directions (about 13 degrees apart, which the
  // refinement closes) plus the principal axes and the file's own axes,
  // one of which is the answer for most heads.
  std::vector<Vec3> dirs = hemisphere(200);
  for (int k = 0; k < 3; ++k) dirs.push_back(Vec3::Unit(k));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  // Of a symmetric set, one principal axis is exactly the plane's normal.
  for (const Vec3& p : pts) cov += (p - centre) * (p - centre).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  for (int k = 0; k < 3; ++k) dirs.push_back(eig.eigenvectors().col(k));
  std::vector<std::pair<double, Vec3>> scored;
  for (const Vec3& d : dirs) {
    const MirrorPlane m{centre, d.normalized(), 0};
    scored.emplace_back(mirror_error(score_sources, coarse, m, coarse_cap), m.normal);
  }
  std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  // Near-symmetries (a round skull is almost symmetric front to back) score
  // close to the true plane on sparse points: the candidates are compared
  // after the fine refinement, on all the points.
  double best_error = 1e300;
  for (size_t k = 0; k < std::min<size_t>(4, scored.size()); ++k) {
    MirrorPlane m = refine(refine_sources, coarse, {centre, scored[k].second, 0}, coarse_cap);
    m = refine(fine_sources, fine, m, fine_cap);
    const double e = mirror_error(fine_sources, fine, m, fine_cap);
    if (e < best_error) { best_error = e; best = m; }
  }
  best.error = best_error / rms;
  return best;
}

}  // namespace facerig
