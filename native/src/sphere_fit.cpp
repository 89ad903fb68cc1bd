#include "facerig/sphere_fit.hpp"

#include <Eigen/QR>
#include <cmath>

namespace facerig {

Sphere fit_sphere(const Points& p) {
  Sphere s;
  const Eigen::Index n = p.rows();
  if (n < 4) return s;
  Eigen::MatrixXd a(n, 4);
  Eigen::VectorXd b(n);
  a.leftCols<3>() = 2 * p;
  a.col(3).setOnes();
  b = p.rowwise().squaredNorm();
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 4) return s;
  const Eigen::Vector4d x = qr.solve(b);
  s.centre = x.head<3>();
  const double r2 = x(3) + s.centre.squaredNorm();
  if (!(r2 > 0)) return s;
  s.radius = std::sqrt(r2);
  const Points offsets = p.rowwise() - s.centre.transpose();
  const Eigen::ArrayXd distance = offsets.rowwise().norm().array();
  s.rms_error = std::sqrt((distance - s.radius).square().mean());
  s.concentration = (offsets.array().colwise() / distance.max(1e-300)).colwise().mean().matrix().norm();
  return s;
}

}  // namespace facerig
