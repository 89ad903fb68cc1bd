#pragma once
// A uniform grid over a point set: nearest-neighbour and radius queries in
// expected constant time when the cell size matches the query scale.
#include <array>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

class SpatialGrid {
 public:
  // points: the set (copied); cell: edge length of a grid cell. The cell is
  // enlarged if needed so the grid has at most ~4 cells per point (a flat
  // array: lookups are an index computation, not a hash).
  SpatialGrid(std::vector<Vec3> points, double cell);

  // Index of the nearest point to q within max_distance, or -1. Cost grows
  // with (max_distance / cell)^3: keep the cell near the query distance.
  int nearest(const Vec3& q, double max_distance) const;
  // Index of the nearest point to q however far (-1 only for an empty set),
  // searched within radii growing from two cells.
  int nearest(const Vec3& q) const;
  // Indices of the points within radius of q.
  void within(const Vec3& q, double radius, std::vector<int>& out) const;
  const Vec3& point(int i) const { return points_[static_cast<size_t>(i)]; }
  size_t size() const { return points_.size(); }

 private:
  std::array<int, 3> cell_of(const Vec3& p) const;  // clamped into the grid
  // f(k) for each slot k of the cells in [lo, hi]
  template <class F> void visit(const std::array<int, 3>& lo, const std::array<int, 3>& hi, F&& f) const;

  std::vector<Vec3> points_;
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> start_;  // CSR: points of cell c are order_[start_[c] .. start_[c+1])
  std::vector<int> order_;
  std::vector<Vec3> sorted_;  // sorted_[k] = points_[order_[k]]
};

}  // namespace facerig
