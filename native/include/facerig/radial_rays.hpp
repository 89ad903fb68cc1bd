#pragma once
// Rays from one point (an eye's centre) forwards out through a set of
// triangles: which triangle each ray leaves through last, and how far out.
// The triangles are binned by where they lie seen from the point (on a
// plane in front of it), so a ray tests only those of its cell.
#include <cmath>
#include <optional>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

struct RadialHit {
  size_t triangle;  // index into the triangles given
  double distance;  // from the origin along the ray
  Vec3 weights;     // barycentric, of the triangle's corners in order
};

class RadialRays {
 public:
  // origin: where every ray starts; front: which way is forwards (only rays
  // with direction . front > 0 are cast, and only triangles wholly in front
  // of the origin are kept: one reaching behind it would reach into every
  // cell; round an eye's centre, those lie on the socket's sides, behind
  // the lids' skin); axis: orthonormal to it (the bins' rows). x:
  // positions, kept by reference (it must outlive this); triangles: corners
  // (rows of x), copied; directions: those rays will be cast in (the cells
  // divide the box round them, and triangles wholly off it are left out).
  RadialRays(const Vec3& origin, const Vec3& axis, const Vec3& front, const Points& x,
             std::vector<Eigen::Vector3i> triangles, const std::vector<Vec3>& directions);

  // The farthest crossing of the ray from the origin along unit `direction`
  // (forwards, one of those given) with any of the triangles; none when it
  // crosses none.
  std::optional<RadialHit> outermost(const Vec3& direction) const;

 private:
  // Where direction d (ahead) meets the plane a unit in front of the origin,
  // in (axis, side) coordinates.
  Eigen::Vector2d image(const Vec3& d) const;
  // The cell holding image q, clamped into the directions' box.
  std::pair<int, int> cell_at(const Eigen::Vector2d& q) const;

  Vec3 origin_, axis_, front_, side_;
  const Points& x_;
  std::vector<Eigen::Vector3i> triangles_;
  int cells_ = 1;  // a side: about the square root of the triangles kept
  Eigen::Vector2d lo_ = Eigen::Vector2d::Constant(HUGE_VAL), hi_ = Eigen::Vector2d::Constant(-HUGE_VAL);  // the directions' box
  std::vector<int> start_, order_;  // CSR: triangles of cell c are order_[start_[c] .. start_[c+1])
};

}  // namespace facerig
