#include "facerig/untangle.hpp"

namespace facerig {

int untangle_triangles(Points& x, const Points& rest, const std::vector<Eigen::Vector3i>& triangles,
                       const std::vector<char>& movable, const std::function<Vec3(int, const Vec3&)>& constrain,
                       const UntangleOptions& o) {
  auto corner = [](const Points& p, int v) { return Vec3(p.row(v).transpose()); };
  int left = 0;
  for (int round = 0; round <= o.rounds; ++round) {
    left = 0;
    for (const Eigen::Vector3i& t : triangles) {
      const Vec3 n0 = (corner(rest, t[1]) - corner(rest, t[0])).cross(corner(rest, t[2]) - corner(rest, t[0]));
      const double area0 = n0.norm();
      if (!(area0 > 0)) continue;
      const Vec3 m = n0 / area0;
      const Vec3 a = corner(x, t[0]), b = corner(x, t[1]), c = corner(x, t[2]);
      const double f = m.dot((b - a).cross(c - a));  // twice the area projected onto the rest plane
      const double target = o.least_area * area0;
      if (f >= target) continue;
      ++left;
      if (round == o.rounds) continue;  // (the last sweep only counts)
      // d f / d corner, cyclically: m x (next corner - previous corner).
      const Vec3 grad[3] = {m.cross(c - b), m.cross(a - c), m.cross(b - a)};
      double norm = 0;
      for (int k = 0; k < 3; ++k)
        if (movable[t[k]]) norm += grad[k].squaredNorm();
      if (!(norm > 0)) continue;
      const double step = (2 * target - f) / norm;  // (aiming past the target: the step is first-order)
      for (int k = 0; k < 3; ++k)
        if (movable[t[k]]) x.row(t[k]) = constrain(t[k], corner(x, t[k]) + step * grad[k]).transpose();
    }
    if (left == 0) break;
  }
  return left;
}

}  // namespace facerig
