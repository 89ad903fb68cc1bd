#pragma once
// The colour space and the Gaussian texture models of paper section 1.2.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

// BT.601 luma and the paper's chroma differences Cr = R - Y, Cg = G - Y,
// Cb = B - Y. The three differences are linearly dependent
// (0.299 Cr + 0.587 Cg + 0.114 Cb = 0), so they span a plane, not a volume.
struct Ycc {
  double y, cr, cg, cb;
};
Ycc to_ycc(const Vec3& rgb);

// The 3-vector the class models see: the colour divided channel by channel
// by this head's skin colour (which takes out skin tone and the colour of the
// light: skin becomes (1, 1, 1) on every head), as (Y, Cr, Cb). Cg adds
// nothing to Cr and Cb (see Ycc); Y is kept because it alone tells a dark
// brow from skin of the same hue (the paper's "black model").
Vec3 skin_relative_colour(const Vec3& rgb, const Vec3& skin_rgb);

// A 3-D Gaussian (paper formula (2)): p(c) = exp(-(c-mu)' S^-1 (c-mu) / 2) /
// ((2 pi)^(3/2) |S|^(1/2)).
struct Gaussian3 {
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  int samples = 0;

  double log_density(const Vec3& c) const;
  double density(const Vec3& c) const;
};

// A Gaussian3 ready to evaluate: the inverse and the normalising constant
// worked out once, for loops over many colours.
class GaussianDensity {
 public:
  explicit GaussianDensity(const Gaussian3& g);
  double log_density(const Vec3& c) const {
    const Vec3 d = c - mean_;
    return log_norm_ - 0.5 * d.dot(inverse_ * d);
  }

 private:
  Vec3 mean_;
  Eigen::Matrix3d inverse_;
  double log_norm_;
};

// Mean and unbiased covariance of the samples (paper: mu and Sigma of formula
// (2)), with `ridge` added to the diagonal so that few or identical samples
// still give a proper density. Throws InputError for fewer than 2 samples.
Gaussian3 fit_gaussian(const std::vector<Vec3>& samples, double ridge);

// The trained class models, in skin_relative_colour space. Skin itself is
// not here: every head gets its own skin model from its cheeks and forehead.
struct TextureModels {
  Gaussian3 lips, brows;
};
// Models from colour reasoning (lips: darker and redder than the skin; brows:
// much darker, of about its hue), used when no trained file is given.
const TextureModels& default_texture_models();

// The small JSON file `facerig train-texture` writes and detection reads.
std::string texture_models_to_json(const TextureModels& models);
// Throws InputError with the reason when the text is not such a file.
TextureModels texture_models_from_json(const std::string& text);

}  // namespace facerig
