#include "facerig/spatial_grid.hpp"

#include <algorithm>
#include <cmath>

namespace facerig {

SpatialGrid::SpatialGrid(std::vector<Vec3> points, double cell) : points_(std::move(points)) {
  if (points_.empty()) return;
  Vec3 lo = points_.front(), hi = lo;
  for (const Vec3& p : points_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 extent = hi - lo;
  // Points on a surface fill few cells of a 3-D grid: cap the cells at a
  // few per point. Finer grids saved no work in the queries (counted in
  // instructions) and their arrays, fresh memory on every call, cost more
  // than the queries: 32 per point made the frame take half as long again.
  const double max_cells = std::max(4096.0, 4.0 * double(points_.size()));
  const double min_cell = std::cbrt(extent.x() * extent.y() * extent.z() / max_cells);
  cell_ = std::max({cell, min_cell, 1e-12 * (1.0 + extent.norm())});
  origin_ = lo;
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(extent[k] / cell_) + 1);
  const size_t cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(cells + 1, 0);
  std::vector<int> slot(points_.size());
  for (size_t i = 0; i < points_.size(); ++i) {
    const auto c = cell_of(points_[i]);
    slot[i] = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
    ++start_[static_cast<size_t>(slot[i]) + 1];
  }
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(points_.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < points_.size(); ++i) order_[fill[slot[i]]++] = static_cast<int>(i);
  // A cell's points side by side: a query reads them in one sweep instead
  // of jumping through the set by index.
  sorted_.resize(points_.size());
  for (size_t k = 0; k < order_.size(); ++k) sorted_[k] = points_[static_cast<size_t>(order_[k])];
}

namespace {
// floor(x) clamped to [0, cells - 1]. Clamping first makes the cast's
// truncation a floor, and spares the call std::floor is on plain x86-64
// (a measurable share of the queries).
int clamped_floor(double x, int cells) { return static_cast<int>(std::clamp(x, 0.0, double(cells - 1))); }
}  // namespace

std::array<int, 3> SpatialGrid::cell_of(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = clamped_floor((p[k] - origin_[k]) / cell_, dims_[k]);
  return c;
}

template <class F>
void SpatialGrid::visit(const std::array<int, 3>& lo, const std::array<int, 3>& hi, F&& f) const {
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const size_t c = (static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x;
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(k);
      }
}

int SpatialGrid::nearest(const Vec3& q, double max_distance) const {
  int best = -1;
  if (points_.empty()) return best;
  double best_d2 = max_distance * max_distance;
  auto scan = [&](size_t c) {
    for (int k = start_[c]; k < start_[c + 1]; ++k) {
      const double d2 = (sorted_[static_cast<size_t>(k)] - q).squaredNorm();
      if (d2 > best_d2) continue;
      const int i = order_[static_cast<size_t>(k)];
      // Ties go to the larger index, whatever order the cells are visited in.
      if (d2 < best_d2 || (d2 == best_d2 && i > best)) { best_d2 = d2; best = i; }
    }
  };
  // Per axis: the query's position in cells, its cell and the range of cells
  // within max_distance; gap(k, c) is the squared distance from q to slab c.
  std::array<double, 3> f{};
  std::array<int, 3> home{}, lo{}, hi{};
  const double reach = max_distance / cell_;
  for (int k = 0; k < 3; ++k) {
    f[k] = (q[k] - origin_[k]) / cell_;
    home[k] = clamped_floor(f[k], dims_[k]);
    lo[k] = clamped_floor(f[k] - reach, dims_[k]);
    hi[k] = clamped_floor(f[k] + reach, dims_[k]);
  }
  auto gap = [&](int k, int c) {
    const double g = c < home[k] ? f[k] - (c + 1) : (c > home[k] ? c - f[k] : 0.0);
    return g > 0 ? g * g * cell_ * cell_ : 0.0;
  };
  // The query's own cell first: its nearest point usually bounds the search
  // so tightly that most of the other cells can be skipped unread.
  auto index = [&](int x, int y, int z) { return (static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x; };
  const size_t home_cell = index(home[0], home[1], home[2]);
  scan(home_cell);
  for (int z = lo[2]; z <= hi[2]; ++z) {
    const double gz = gap(2, z);
    if (gz > best_d2) continue;
    for (int y = lo[1]; y <= hi[1]; ++y) {
      const double gyz = gz + gap(1, y);
      if (gyz > best_d2) continue;
      for (int x = lo[0]; x <= hi[0]; ++x) {
        const size_t c = index(x, y, z);
        if (c != home_cell && gyz + gap(0, x) <= best_d2) scan(c);
      }
    }
  }
  return best;
}

int SpatialGrid::nearest(const Vec3& q) const {
  if (points_.empty()) return -1;
  // No point lies farther than the grid's farthest corner.
  const Vec3 extent = cell_ * Vec3(dims_[0], dims_[1], dims_[2]);
  const double farthest = (q - origin_).cwiseAbs().cwiseMax((q - origin_ - extent).cwiseAbs()).norm() * (1 + 1e-9);
  for (double r = 2 * cell_;; r = std::min(4 * r, farthest)) {
    const int k = nearest(q, r);
    if (k >= 0 || r >= farthest) return k;
  }
}

void SpatialGrid::within(const Vec3& q, double radius, std::vector<int>& out) const {
  out.clear();
  if (points_.empty()) return;
  visit(cell_of(q - Vec3::Constant(radius)), cell_of(q + Vec3::Constant(radius)), [&](int k) {
    if ((sorted_[static_cast<size_t>(k)] - q).squaredNorm() <= radius * radius) out.push_back(order_[static_cast<size_t>(k)]);
  });
}

}  // namespace facerig
