#include "facerig/gaussian_mixture.hpp"

#include <algorithm>
#include <cmath>

namespace facerig {

void Mixture::prepare() {
  densities_.clear();
  log_weights_.clear();
  for (size_t k = 0; k < components.size(); ++k) {
    densities_.emplace_back(components[k]);
    log_weights_.push_back(std::log(weights[k]));
  }
}

std::vector<double> Mixture::log_joint(const Vec3& c) const {
  std::vector<double> out(components.size());
  const bool prepared = densities_.size() == components.size();
  for (size_t k = 0; k < components.size(); ++k)
    out[k] = prepared ? log_weights_[k] + densities_[k].log_density(c)
                      : std::log(weights[k]) + components[k].log_density(c);
  return out;
}

std::vector<double> Mixture::posteriors(const Vec3& c) const {
  std::vector<double> l = log_joint(c);
  const double top = *std::max_element(l.begin(), l.end());
  double sum = 0;
  for (double& x : l) sum += (x = std::exp(x - top));
  for (double& x : l) x /= sum;
  return l;
}

Mixture fit_mixture(const std::vector<Vec3>& samples, Mixture m, int iterations, double ridge, double min_weight) {
  const size_t n = samples.size(), K = m.components.size();
  if (n == 0 || K == 0) return m;
  std::vector<std::vector<double>> r(n);
  m.prepare();
  for (int it = 0; it < iterations; ++it) {
    for (size_t i = 0; i < n; ++i) r[i] = m.posteriors(samples[i]);
    for (size_t k = 0; k < K; ++k) {
      double total = 0;
      Vec3 mean = Vec3::Zero();
      for (size_t i = 0; i < n; ++i) {
        total += r[i][k];
        mean += r[i][k] * samples[i];
      }
      if (total < 1e-9) continue;  // keeps its previous shape
      mean /= total;
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (size_t i = 0; i < n; ++i) cov += r[i][k] * (samples[i] - mean) * (samples[i] - mean).transpose();
      cov /= total;
      cov.diagonal().array() += ridge;
      m.components[k].mean = mean;
      if (k >= m.keep_covariance.size() || !m.keep_covariance[k]) m.components[k].covariance = cov;
      m.components[k].samples = static_cast<int>(std::lround(total));
      m.weights[k] = std::max(min_weight, total / double(n));
    }
    double sum = 0;
    for (double w : m.weights) sum += w;
    for (double& w : m.weights) w /= sum;
    m.prepare();
  }
  return m;
}

}  // namespace facerig
