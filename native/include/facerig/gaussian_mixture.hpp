#pragma once
// A mixture of 3-D Gaussians fitted by expectation-maximisation (the paper's
// abstract: "the Gaussian Mixture Model of CrCb"): the class models adapt to
// the colours one region of one head actually has.
#include <vector>

#include "facerig/colour_model.hpp"

namespace facerig {

struct Mixture {
  Mixture() = default;
  Mixture(std::vector<Gaussian3> c, std::vector<double> w, std::vector<char> keep = {})
      : components(std::move(c)), weights(std::move(w)), keep_covariance(std::move(keep)) {
    prepare();
  }

  std::vector<Gaussian3> components;
  std::vector<double> weights;  // sum to 1
  // Components whose covariance EM keeps (only their mean and weight
  // move); empty = none.
  std::vector<char> keep_covariance;
  // log(weight_k p_k(c)) of every component.
  std::vector<double> log_joint(const Vec3& c) const;
  // Posterior probability of each component for c.
  std::vector<double> posteriors(const Vec3& c) const;
  // Works out each component's density once; call after changing the
  // components or weights (fit_mixture does). Without it the two functions
  // above still work, only slower.
  void prepare();

 private:
  std::vector<GaussianDensity> densities_;
  std::vector<double> log_weights_;
};

// Runs `iterations` EM steps from `initial`. `ridge` is added to every
// covariance's diagonal and weights stay above `min_weight`, so a component
// that finds few samples stays a proper, wide density instead of collapsing
// onto one point.
Mixture fit_mixture(const std::vector<Vec3>& samples, Mixture initial, int iterations, double ridge,
                    double min_weight);

}  // namespace facerig
