#include "facerig/symmetry.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "facerig/spatial_grid.hpp"

namespace facerig {
namespace {

Vec3 reflect(const Vec3& p, const MirrorPlane& m) { return p - 2.0 * (p - m.point).dot(m.normal) * m.normal; }

// Mean distance from each mirrored sample to its nearest sample, capped so a
// missing part (an open neck, one ear hidden in hair) cannot dominate.
// Infinity as soon as the mean must come out above `worse_than`: a
// candidate that cannot make the cut needs no exact score, and the samples
// of far-off candidates land in empty space, where a query (finding
// nothing) costs the most.
double mirror_error(const std::vector<Vec3>& pts, const SpatialGrid& grid, const MirrorPlane& m, double cap,
                    double worse_than = std::numeric_limits<double>::infinity()) {
  if (pts.empty()) return cap;
  const double budget = worse_than * double(pts.size());
  double sum = 0;
  for (const Vec3& p : pts) {
    const Vec3 q = reflect(p, m);
    const int j = grid.nearest(q, cap);
    sum += j < 0 ? cap : (grid.point(j) - q).norm();
    if (sum > budget) return std::numeric_limits<double>::infinity();
  }
  return sum / double(pts.size());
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
MirrorPlane refine(const std::vector<Vec3>& pts, const SpatialGrid& grid, MirrorPlane m, double cap, int steps) {
  std::vector<double> dist;
  std::vector<std::pair<Vec3, Vec3>> pairs;  // (reflected point, its match)
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  c /= double(pts.size());
  for (int iter = 0; iter < steps; ++iter) {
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
    const bool settled = n.dot(m.normal) > 1 - 1e-7;  // within 0.03 degrees
    m.normal = n;
    m.point = 0.5 * (c + A * c + t);
    if (settled) break;
  }
  return m;
}

// Sparse copies of the points: the first k of one fixed-seed shuffle, so
// every copy is a prefix of the next larger one. A stride could fall in
// step with the input's own order (points listed in mirror pairs, say) and
// keep only one side.
class Subsets {
 public:
  explicit Subsets(const std::vector<Vec3>& pts) : pts_(pts), order_(pts.size()) {
    std::iota(order_.begin(), order_.end(), 0);
    std::mt19937 rng(12345);
    std::shuffle(order_.begin(), order_.end(), rng);
  }
  std::vector<Vec3> first(size_t k) const {
    if (pts_.size() <= k) return pts_;
    std::vector<Vec3> out;
    out.reserve(k);
    for (size_t i = 0; i < k; ++i) out.push_back(pts_[order_[i]]);
    return out;
  }

 private:
  const std::vector<Vec3>& pts_;
  std::vector<size_t> order_;
};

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

  // The search narrows in stages: a wide net on a sparse copy of the points
  // finds the basins (a wide cap tolerates candidates 20 degrees off), then
  // the survivors are refined against all the points with tighter caps:
  // against a sparse copy, sampling noise would hide how much better the
  // true plane mirrors than a near-symmetry (a round skull is almost
  // symmetric front to back) does. One grid serves both tighter caps (its
  // queries are exact for any cap): a second, finer grid for the fine cap
  // cost more to build than its queries saved.
  const double wide_cap = 0.2 * rms, coarse_cap = 0.1 * rms, fine_cap = 0.04 * rms;
  const Subsets subsets(pts);
  const SpatialGrid wide(subsets.first(2000), wide_cap), all(pts, coarse_cap);

  // Candidates: a sphere of directions (about 25 degrees apart) plus the
  // file's own axes (the answer for most heads) and the principal axes (of
  // an exactly symmetric set, one is exactly the plane's normal). The
  // likeliest come first, so the bar for the rest is set early.
  // Starts that lead to one plane are refined once: the axes and the
  // principal axes often coincide, and those that differ mostly converge
  // to the same plane (on the scan, ICT and MediaPipe heads, the coarse and
  // fine stages refined two copies of one plane).
  auto same_plane = [&](const MirrorPlane& a, const MirrorPlane& b) {
    return std::abs(a.normal.dot(b.normal)) > std::cos(2.0 * M_PI / 180.0) &&
           std::abs((b.point - a.point).dot(a.normal)) < 0.02 * rms;
  };
  std::vector<Vec3> dirs;
  for (int k = 0; k < 3; ++k) dirs.push_back(Vec3::Unit(k));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : pts) cov += (p - centre) * (p - centre).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  for (int k = 0; k < 3; ++k) dirs.push_back(eig.eigenvectors().col(k));
  for (const Vec3& d : hemisphere(70)) dirs.push_back(d);
  constexpr size_t kWideKeep = 6;
  std::vector<std::pair<double, MirrorPlane>> stage;
  std::vector<double> bar;  // the kWideKeep best scores so far, ascending
  const std::vector<Vec3> few = subsets.first(100);
  for (const Vec3& d : dirs) {
    const MirrorPlane m{centre, d.normalized(), 0};
    if (std::any_of(stage.begin(), stage.end(), [&](const auto& s) { return same_plane(s.second, m); })) continue;
    const double error =
        mirror_error(few, wide, m, wide_cap, bar.size() < kWideKeep ? std::numeric_limits<double>::infinity() : bar.back());
    stage.emplace_back(error, m);
    bar.insert(std::upper_bound(bar.begin(), bar.end(), error), error);
    if (bar.size() > kWideKeep) bar.pop_back();
  }
  // Each stage refines its best `keep` distinct planes on a grid and scores
  // them there. The wide stage only has to pull each start into its basin:
  // on 200 samples its planes wander 0.2-0.5 degrees a step for as long as
  // they are let (the scan), so it stops after 4 steps and the coarse stage
  // goes on from there. The coarse and fine stages each refine the two best
  // distinct planes: near-symmetries a few degrees apart can swap places
  // between the coarse and the fine cap (ICT 7008: 6 degrees apart, the
  // coarse cap preferred the one the fine cap ranks second).
  auto narrow = [&](size_t keep, const SpatialGrid& grid, double cap, size_t sources, int steps) {
    std::sort(stage.begin(), stage.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::pair<double, MirrorPlane>> distinct;
    for (const auto& s : stage)
      if (distinct.size() < keep &&
          std::none_of(distinct.begin(), distinct.end(), [&](const auto& d) { return same_plane(d.second, s.second); }))
        distinct.push_back(s);
    stage = std::move(distinct);
    const std::vector<Vec3> from = subsets.first(sources);
    for (auto& [error, m] : stage) {
      m = refine(from, grid, m, cap, steps);
      error = mirror_error(from, grid, m, cap);
    }
  };
  narrow(kWideKeep, wide, wide_cap, 200, 4);
  narrow(2, all, coarse_cap, 300, 10);
  narrow(2, all, fine_cap, 1000, 10);
  std::sort(stage.begin(), stage.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  best = stage.front().second;
  best.error = stage.front().first / rms;
  return best;
}

}  // namespace facerig
