// The texture stage: the head's skin colour, then lips and brows judged
// against it, then the mouth corners sharpened with the lip corners.
#include "facerig/texture_landmarks.hpp"

namespace facerig {
namespace {

constexpr Landmark kTextureLandmarks[] = {Landmark::brow_inner_L,     Landmark::brow_inner_R, Landmark::brow_outer_L,
                                          Landmark::brow_outer_R,     Landmark::lip_upper_center,
                                          Landmark::lip_lower_center, Landmark::lip_corner_L, Landmark::lip_corner_R};

// The vertex nearest `target`, walking over the rings from `start` (the
// target lies between two nearby vertices, so the walk is a few steps).
int nearest_by_walk(const SearchContext& s, int start, const Vec3& target) {
  auto distance = [&](int v) { return (s.mesh.vertices.row(v).transpose() - target).squaredNorm(); };
  int v = s.analysis.topology.representative[start];
  for (bool moved = true; moved;) {
    moved = false;
    int best = v;
    s.analysis.topology.for_each_neighbour(v, [&](int w) {
      if (s.analysis.skin[w] && distance(w) < distance(best)) best = w;
    });
    if (best != v) { v = best; moved = true; }
  }
  return v;
}

// Both cues see the same anatomical point: where they agree their mean is
// steadier than either; where they do not, one of them caught something else
// (a fold of the cheek, a shadow) and the more confident one is kept.
LandmarkPoint combine(const SearchContext& s, const LandmarkPoint& shape, const LandmarkPoint& colour,
                      double agreement) {
  if (!colour.found) return shape;
  if (!shape.found) return colour;
  if ((shape.position - colour.position).norm() > agreement * s.unit())
    return shape.confidence >= colour.confidence ? shape : colour;
  const int v = nearest_by_walk(s, shape.vertex, 0.5 * (shape.position + colour.position));
  return point_at(s.mesh, v, 0.5 * (shape.confidence + colour.confidence));
}

}  // namespace

void find_texture_landmarks(const SearchContext& ctx, const VertexColours& raw, const TextureModels& models,
                            const TextureOptions& options, Landmarks& out) {
  auto all_missing = [&](const std::string& reason) {
    for (Landmark l : kTextureLandmarks) out[l] = missing(reason);
  };
  if (!raw.any()) return all_missing(raw.missing_reason);
  const HeadColours head = head_colours(ctx, raw, options);
  if (head.skin.samples == 0) return all_missing("the cheeks and forehead have no colour to learn the skin from");
  const ColourJudge judge = head_colour_judge(head.colours, head.skin, models, options.class_margin);
  const TextureContext t{ctx, judge, options};
  const Landmarks geometric = out;
  find_lips(t, geometric, out);
  find_brows(t, geometric, out);
  for (const auto& [mouth, lip] : {std::pair{Landmark::mouth_corner_L, Landmark::lip_corner_L},
                                   std::pair{Landmark::mouth_corner_R, Landmark::lip_corner_R}})
    out[mouth] = combine(ctx, geometric[mouth], out[lip], options.corner_agreement);
}

}  // namespace facerig
