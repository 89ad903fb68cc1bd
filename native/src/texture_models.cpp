// Default texture models and their JSON form.
#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "facerig/colour_model.hpp"

namespace facerig {
namespace {

constexpr const char* kFormat = "facerig-texture-models";

Gaussian3 gaussian(const Vec3& mean, const Vec3& sigma) {
  Gaussian3 g;
  g.mean = mean;
  g.covariance = sigma.cwiseAbs2().asDiagonal();
  return g;
}

nlohmann::json to_json(const Gaussian3& g) {
  nlohmann::json cov = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) cov.push_back({g.covariance(r, 0), g.covariance(r, 1), g.covariance(r, 2)});
  return {{"mean", {g.mean.x(), g.mean.y(), g.mean.z()}}, {"covariance", cov}, {"samples", g.samples}};
}

Gaussian3 from_json(const nlohmann::json& j, const std::string& name) {
  Gaussian3 g;
  const auto& mean = j.at("mean");
  const auto& cov = j.at("covariance");
  if (mean.size() != 3 || cov.size() != 3) throw InputError("texture model '" + name + "' is not 3-D");
  for (int r = 0; r < 3; ++r) {
    g.mean(r) = mean.at(r).get<double>();
    if (cov.at(r).size() != 3) throw InputError("texture model '" + name + "' has a malformed covariance");
    for (int c = 0; c < 3; ++c) g.covariance(r, c) = cov.at(r).at(c).get<double>();
  }
  g.samples = j.value("samples", 0);
  if (!g.mean.allFinite() || !g.covariance.allFinite() || (g.covariance - g.covariance.transpose()).norm() > 1e-9 ||
      g.covariance.llt().info() != Eigen::Success)
    throw InputError("texture model '" + name + "' needs a finite mean and a symmetric positive definite covariance");
  return g;
}

}  // namespace

const TextureModels& default_texture_models() {
  // In skin-relative (Y, Cr, Cb), where skin sits at (1, 0, 0). Lips reflect
  // about 0.7 of the skin's light with relatively more red (painted and
  // photographed lips range 0.55-0.9 in luma, +0.05-0.25 in Cr); brow hairs
  // are dark (0.15-0.6 of the skin's luma) with little hue of their own.
  static const TextureModels models{gaussian({0.70, 0.14, -0.03}, {0.15, 0.07, 0.06}),
                                    gaussian({0.38, 0.01, -0.01}, {0.16, 0.05, 0.05})};
  return models;
}

std::string texture_models_to_json(const TextureModels& models) {
  const nlohmann::json j = {{"format", kFormat},
                            {"version", 1},
                            {"space", "colour / skin colour per channel, then (Y, Cr, Cb) with BT.601 luma"},
                            {"lips", to_json(models.lips)},
                            {"brows", to_json(models.brows)}};
  return j.dump(1);
}

TextureModels texture_models_from_json(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("texture models are not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw InputError(std::string("not a texture model file (expected \"format\": \"") + kFormat + "\")");
  try {
    return {from_json(j.at("lips"), "lips"), from_json(j.at("brows"), "brows")};
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("texture model file is incomplete: ") + e.what());
  }
}

}  // namespace facerig
