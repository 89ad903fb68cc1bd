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
  s.rms_error = std::sqrt(((p.rowwise() - s.centre.transpose()).rowwise().norm().array() - s.radius).square().mean());
  return s;
}

}  // namespace facerig
