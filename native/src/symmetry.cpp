#include "facerig/symmetry.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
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

// Mirror ICP: reflect the points in the current plane, match each to its
// nearest point, and find the rigid motion (Kabsch) that best lays the
// reflected points onto their matches. Motion after reflection is a new
// improper isometry x -> A x + t; for a symmetric surface it is a reflection,
// whose plane is the update: the normal is the direction A flips (the null
// vector of A + I) and the plane halves the way from x to its image.
// (Estimating the normal from the match vectors directly is biased: the
// nearest point slides along the surface wherever the surface is oblique.)
MirrorPlane refine(const std::vector<Vec3>& pts, const SpatialGrid& grid, MirrorPlane m, double cap) {
  std::vector<double> dist;
  std::vector<std::pair<Vec3, Vec3>> pairs;  // (reflected point, its match)
  for (int iter = 0; iter < 15; ++iter) {
    pairs.clear();
    dist.clear();
    for (const Vec3& p : pts) {
      const Vec3 r = reflect(p, m);
      const int j = grid.nearest(r, cap);
      if (j < 0) continue;
      pairs.emplace_back(r, grid.point(j));
      dist.push_back((grid.point(j) - r).norm());
    }
    if (pairs.size() < 8) break;
    std::vector<double> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double keep = 2.5 * sorted[sorted.size() / 2] + 1e-12;
    Vec3 cr = Vec3::Zero(), cq = Vec3::Zero();
    int used = 0;
    for (size_t k = 0; k < pairs.size(); ++k)
      if (dist[k] <= keep) { cr += pairs[k].first; cq += pairs[k].second; ++used; }
    if (used < 8) break;
    cr /= used;
    cq /= used;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (size_t k = 0; k < pairs.size(); ++k)
      if (dist[k] <= keep) H += (pairs[k].first - cr) * (pairs[k].second - cq).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
    const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
    // The whole map: x -> R (S x) + t with S the current reflection.
    const Eigen::Matrix3d S = Eigen::Matrix3d::Identity() - 2 * m.normal * m.normal.transpose();
    const Eigen::Matrix3d A = R * S;
    const Vec3 t = cq - R * cr + R * (2 * m.normal.dot(m.point) * m.normal);
    Eigen::JacobiSVD<Eigen::Matrix3d> flip(A + Eigen::Matrix3d::Identity(), Eigen::ComputeFullV);
    Vec3 n = flip.matrixV().col(2);
    if (n.dot(m.normal) < 0) n = -n;
    // A point on the plane: half way from the centroid c to its image A c + t.
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : pts) c += p;
    c /= double(pts.size());
    const bool settled = n.dot(m.normal) > 1 - 1e-8;
    m.normal = n;
    m.point = 0.5 * (c + A * c + t);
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
  const std::vector<Vec3> score_sources = subsample(pts, 400), refine_sources = subsample(pts, 1000),
                          fine_sources = subsample(pts, 3000);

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
