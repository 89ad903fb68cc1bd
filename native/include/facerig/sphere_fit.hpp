#pragma once
// The sphere nearest a set of points (an eyeball part's centre and radius).
#include "facerig/mesh.hpp"

namespace facerig {

struct Sphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
  double rms_error = 0;  // RMS of |p - centre| - radius over the points
  // Length of the mean unit direction from the centre to the points: 0 for
  // points all round the sphere, about 0.5 for a hemisphere, 1 for a single
  // spot. A small patch fits some sphere closely but says little about which.
  double concentration = 1;
};

// Algebraic least squares: |p|^2 = 2 c.p + (r^2 - |c|^2) is linear in c and
// r^2 - |c|^2, solved with Eigen's QR; exact for points on a sphere and
// close to the geometric fit for points near one. Needs at least 4 points not
// on one plane; otherwise radius is 0.
Sphere fit_sphere(const Points& points);

}  // namespace facerig
