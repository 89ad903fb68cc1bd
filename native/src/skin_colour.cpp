// The head's own skin colour, and judging every other colour against it.
#include <algorithm>
#include <cmath>

#include "facerig/texture_landmarks.hpp"

namespace facerig {

SkinColour estimate_skin_colour(const SearchContext& ctx, const VertexColours& colours, const TextureOptions& o) {
  const auto& front = ctx.analysis.front;
  std::vector<char> allowed(front.size(), 0);
  for (size_t v = 0; v < front.size(); ++v) allowed[v] = front[v] && colours.valid[v];
  std::vector<Vec3> rgb;
  for (const auto& [x, y] : {std::pair{o.cheek_x, o.cheek_y}, {-o.cheek_x, o.cheek_y}, {0.0, o.forehead_y}}) {
    const int seed = place_seed(ctx, x * ctx.unit(), y * ctx.unit(), allowed);
    if (seed < 0) continue;
    for (int v : search_region(ctx, seed, o.skin_radius, allowed).vertices) rgb.push_back(colours.rgb.row(v));
  }
  SkinColour skin;
  if (rgb.size() < 8) return skin;
  // The median, not the mean: a mole, a stubble patch or a highlight in a
  // patch must not shift the reference.
  for (int c = 0; c < 3; ++c) {
    std::vector<double> channel(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i) channel[i] = rgb[i](c);
    skin.rgb(c) = quantile(channel, 0.5);
  }
  std::vector<Vec3> relative;
  for (const Vec3& c : rgb) relative.push_back(skin_relative_colour(c, skin.rgb));
  // The ridge: a flat-painted texture has almost no spread, and the model
  // must still let shading and noise of a few percent count as skin.
  const double ridge = 0.03 * 0.03;
  skin.model = fit_gaussian(relative, ridge);
  // Refit without the outliers (beyond the 99 % Mahalanobis radius of 3-D).
  std::vector<Vec3> inliers;
  const double normal_log = skin.model.log_density(skin.model.mean);
  for (const Vec3& c : relative)
    if (2.0 * (normal_log - skin.model.log_density(c)) < 11.34) inliers.push_back(c);
  if (inliers.size() >= 8) skin.model = fit_gaussian(inliers, ridge);
  skin.samples = static_cast<int>(inliers.size());
  return skin;
}

HeadColours head_colours(const SearchContext& ctx, const VertexColours& raw, const TextureOptions& o) {
  HeadColours h;
  h.colours = smooth_colours(ctx.analysis.topology, raw, static_cast<int>(o.smooth_rings));
  h.skin = estimate_skin_colour(ctx, h.colours, o);
  return h;
}

ColourJudge head_colour_judge(const VertexColours& colours, const SkinColour& skin, const TextureModels& models,
                              double margin) {
  Mixture m{{skin.model, models.lips, models.brows}, {1.0 / 3, 1.0 / 3, 1.0 / 3}};
  return {colours, skin.rgb, std::move(m), {ColourClass::skin, ColourClass::lips, ColourClass::brows}, margin};
}

ColourClass ColourJudge::judge(int v) const {
  if (!colours.valid[v]) return ColourClass::none;
  const std::vector<double> l = mixture.log_joint(feature(v));
  const size_t best = static_cast<size_t>(std::max_element(l.begin(), l.end()) - l.begin());
  for (size_t k = 0; k < l.size(); ++k)
    if (k != best && l[best] - l[k] < margin) return ColourClass::none;
  return labels[best];
}

double ColourJudge::posterior(int v, ColourClass c) const {
  if (!colours.valid[v]) return 0;
  const std::vector<double> p = mixture.posteriors(feature(v));
  double sum = 0;
  for (size_t k = 0; k < p.size(); ++k) sum += labels[k] == c ? p[k] : 0.0;
  return sum;
}

double ColourJudge::mean_posterior(const std::vector<int>& vertices, ColourClass c) const {
  double sum = 0;
  for (int v : vertices) sum += posterior(v, c);
  return vertices.empty() ? 0 : sum / double(vertices.size());
}

}  // namespace facerig
