#include "facerig/radial_rays.hpp"

#include <algorithm>
#include <cmath>

namespace facerig {
namespace {

// Where the ray o + t d (t > 0) crosses the triangle a, b, c (Moller and
// Trumbore 1997), if it does: t and the barycentric weights of b and c.
std::optional<Vec3> crossing(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return std::nullopt;
  const Vec3 s = o - a;
  const double u = s.dot(h) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return std::nullopt;
  const double t = e2.dot(q) / det;
  return t > 0 ? std::optional<Vec3>(Vec3(t, u, v)) : std::nullopt;
}

}  // namespace

RadialRays::RadialRays(const Vec3& origin, const Vec3& axis, const Vec3& front, const Points& x,
                       std::vector<Eigen::Vector3i> triangles, const std::vector<Vec3>& directions)
    : origin_(origin), axis_(axis), front_(front), side_(axis.cross(front)), x_(x), triangles_(std::move(triangles)) {
  for (const Vec3& u : directions)
    if (u.dot(front_) > 0) lo_ = lo_.cwiseMin(image(u)), hi_ = hi_.cwiseMax(image(u));
  // (the cells divide the box out to kFar, 72 degrees off `front`: beyond it
  // the images run off to infinity and would leave the cells in front
  // holding nearly every triangle; what lies beyond goes to the border cells)
  constexpr double kFar = 3;
  const Eigen::Vector2d box_lo = lo_, box_hi = hi_;
  lo_ = lo_.cwiseMax(-kFar), hi_ = hi_.cwiseMin(kFar);
  // Seen from the origin on the plane a unit in front of it, a triangle
  // wholly in front is the triangle of its corners' images (straight lines
  // stay straight), so its box there holds every ray that crosses it.
  struct Box {
    Eigen::Vector2d lo, hi;
  };
  std::vector<Box> boxes;
  std::vector<int> boxed;
  for (size_t t = 0; t < triangles_.size(); ++t) {
    Box b{Eigen::Vector2d::Constant(HUGE_VAL), Eigen::Vector2d::Constant(-HUGE_VAL)};
    int ahead = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = x_.row(triangles_[t][k]).transpose() - origin_;
      if (d.dot(front_) > 1e-12 * d.norm()) {
        ++ahead;
        const Eigen::Vector2d q = image(d);
        b.lo = b.lo.cwiseMin(q), b.hi = b.hi.cwiseMax(q);
      }
    }
    if (ahead == 3) {
      // (none of the rays cast meets one off their box)
      if ((b.lo.array() <= box_hi.array()).all() && (b.hi.array() >= box_lo.array()).all())
        boxes.push_back(b), boxed.push_back(static_cast<int>(t));
    }
  }
  cells_ = std::clamp(static_cast<int>(2 * std::sqrt(static_cast<double>(boxes.size()))), 1, 256);
  // (a counting sort into cells)
  start_.assign(static_cast<size_t>(cells_ * cells_ + 1), 0);
  auto each_cell = [&](const Box& b, auto&& f) {
    const auto [i0, j0] = cell_at(b.lo);
    const auto [i1, j1] = cell_at(b.hi);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) f(static_cast<size_t>(i * cells_ + j));
  };
  for (const Box& b : boxes) each_cell(b, [&](size_t c) { ++start_[c + 1]; });
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  order_.resize(static_cast<size_t>(start_.back()));
  std::vector<int> next(start_.begin(), start_.end() - 1);
  for (size_t k = 0; k < boxes.size(); ++k)
    each_cell(boxes[k], [&](size_t c) { order_[static_cast<size_t>(next[c]++)] = boxed[k]; });
}

Eigen::Vector2d RadialRays::image(const Vec3& d) const {
  return Eigen::Vector2d(d.dot(axis_), d.dot(side_)) / d.dot(front_);
}

std::pair<int, int> RadialRays::cell_at(const Eigen::Vector2d& q) const {
  // (clamped before the cast: a box of rays all to one side, as a profile's,
  // is a rounding error wide, and a triangle's image past it was a bin past
  // INT_MAX, which cast to INT_MIN and so into the first bin, not the last)
  auto bin = [&](int i) {
    const double w = hi_[i] - lo_[i];
    return w > 0 ? static_cast<int>(std::clamp(std::floor((q[i] - lo_[i]) / w * cells_), 0.0, cells_ - 1.0)) : 0;
  };
  return {bin(0), bin(1)};
}

std::optional<RadialHit> RadialRays::outermost(const Vec3& direction) const {
  std::optional<RadialHit> best;
  auto test = [&](int t) {
    const Eigen::Vector3i& c = triangles_[static_cast<size_t>(t)];
    const std::optional<Vec3> hit = crossing(origin_, direction, x_.row(c[0]).transpose(), x_.row(c[1]).transpose(),
                                             x_.row(c[2]).transpose());
    if (hit && (!best || hit->x() > best->distance))
      best = RadialHit{static_cast<size_t>(t), hit->x(), Vec3(1 - hit->y() - hit->z(), hit->y(), hit->z())};
  };
  if (!(direction.dot(front_) > 0)) return std::nullopt;
  const Eigen::Vector2d q = image(direction);
  const auto [i, j] = cell_at(q);
  const size_t cell = static_cast<size_t>(i * cells_ + j);
  for (int k = start_[cell]; k < start_[cell + 1]; ++k) test(order_[static_cast<size_t>(k)]);
  return best;
}

}  // namespace facerig
