#include "facerig/texture_training.hpp"

#include <nlohmann/json.hpp>

#include "facerig/texture_landmarks.hpp"

namespace facerig {
namespace {

constexpr size_t kMinSamples = 20;
// The trained spread gets a floor: a flat-painted example has none, and the
// model must still accept the shading and texel noise of other heads.
constexpr double kRidge = 0.03 * 0.03;

}  // namespace

void labels_from_mask(const Mesh& mesh, const std::vector<Texture>& textures, const Image& mask,
                      std::vector<char>& lips, std::vector<char>& brows) {
  if (mesh.corner_uvs.rows() != 3 * mesh.triangles.rows())
    throw InputError("a label image needs a mesh with UVs");
  lips.assign(static_cast<size_t>(mesh.vertices.rows()), 0);
  brows = lips;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (!mesh.triangle_material.empty()) {
      const int m = mesh.triangle_material[t];
      if (m < 0 || m >= static_cast<int>(textures.size()) || textures[m].empty()) continue;
    }
    for (int c = 0; c < 3; ++c) {
      const auto uv = mesh.corner_uvs.row(3 * t + c);
      const Vec3 label = sample_bilinear(mask, uv(0), uv(1));
      const int v = mesh.triangles(t, c);
      lips[v] |= label.x() > 0.5;
      brows[v] |= label.y() > 0.5;
    }
  }
}

void labels_from_json(const std::string& text, Eigen::Index vertex_count, std::vector<char>& lips,
                      std::vector<char>& brows) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("labels are not valid JSON: ") + e.what());
  }
  auto read = [&](const char* key, std::vector<char>& out) {
    out.assign(static_cast<size_t>(vertex_count), 0);
    if (!j.contains(key)) return;
    for (const auto& v : j.at(key)) {
      if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() >= vertex_count)
        throw InputError(std::string("label '") + key + "' names a vertex outside 0.." +
                         std::to_string(vertex_count - 1));
      out[v.get<size_t>()] = 1;
    }
  };
  if (!j.is_object()) throw InputError("labels must be a JSON object {\"lips\": [...], \"brows\": [...]}");
  read("lips", lips);
  read("brows", brows);
}

TextureModels train_texture_models(const std::vector<LabelledHead>& heads, const DetectOptions& options) {
  std::vector<Vec3> lips, brows;
  for (const LabelledHead& h : heads) {
    const Detection d = detect_landmarks(h.mesh, options, h.textures);
    if (!d.colours.any()) throw InputError(h.name + ": " + d.colours.missing_reason);
    const SearchContext ctx{h.mesh, d.analysis, options.geometric};
    const HeadColours head = head_colours(ctx, d.colours, options.texture);
    if (head.skin.samples == 0) throw InputError(h.name + ": the cheeks and forehead have no colour");
    for (Eigen::Index v = 0; v < h.mesh.vertices.rows(); ++v) {
      if (!head.colours.valid[v]) continue;
      const Vec3 c = skin_relative_colour(head.colours.rgb.row(v).transpose(), head.skin.rgb);
      if (h.lips[v]) lips.push_back(c);
      if (h.brows[v]) brows.push_back(c);
    }
  }
  for (const auto& [name, samples] : {std::pair{"lips", &lips}, std::pair{"brows", &brows}})
    if (samples->size() < kMinSamples)
      throw InputError(std::string("only ") + std::to_string(samples->size()) + " " + name +
                       " vertices are labelled; training needs at least " + std::to_string(kMinSamples));
  return {fit_gaussian(lips, kRidge), fit_gaussian(brows, kRidge)};
}

}  // namespace facerig
