#include "facerig/colour_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace facerig {

Ycc to_ycc(const Vec3& rgb) {
  const double y = 0.299 * rgb.x() + 0.587 * rgb.y() + 0.114 * rgb.z();
  return {y, rgb.x() - y, rgb.y() - y, rgb.z() - y};
}

Vec3 skin_relative_colour(const Vec3& rgb, const Vec3& skin_rgb) {
  // A channel the skin has almost none of would blow up: floor it.
  const Vec3 relative = rgb.cwiseQuotient(skin_rgb.cwiseMax(1e-3));
  const Ycc c = to_ycc(relative);
  return {c.y, c.cr, c.cb};
}

GaussianDensity::GaussianDensity(const Gaussian3& g) : mean_(g.mean) {
  const Eigen::LLT<Eigen::Matrix3d> llt(g.covariance);
  inverse_ = llt.solve(Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d l = llt.matrixL();
  const double log_det = 2.0 * (std::log(l(0, 0)) + std::log(l(1, 1)) + std::log(l(2, 2)));
  log_norm_ = -0.5 * (log_det + 3.0 * std::log(2.0 * M_PI));
}

double Gaussian3::log_density(const Vec3& c) const { return GaussianDensity(*this).log_density(c); }

double Gaussian3::density(const Vec3& c) const { return std::exp(log_density(c)); }

Gaussian3 fit_gaussian(const std::vector<Vec3>& samples, double ridge) {
  if (samples.size() < 2) throw InputError("a colour model needs at least 2 samples");
  Gaussian3 g;
  g.samples = static_cast<int>(samples.size());
  for (const Vec3& s : samples) g.mean += s;
  g.mean /= static_cast<double>(samples.size());
  g.covariance.setZero();
  for (const Vec3& s : samples) g.covariance += (s - g.mean) * (s - g.mean).transpose();
  g.covariance /= static_cast<double>(samples.size() - 1);
  g.covariance.diagonal().array() += ridge;
  return g;
}

}  // namespace facerig
