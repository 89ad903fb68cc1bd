#pragma once
// The texture search (paper sections 1.2, 2.1 and 2.3): lips and brows found
// from colour, their contours and end points: the 8 texture landmarks.
#include <string>
#include <utility>
#include <vector>

#include "facerig/colour_model.hpp"
#include "facerig/gaussian_mixture.hpp"
#include "facerig/search.hpp"
#include "facerig/texture_options.hpp"
#include "facerig/vertex_colours.hpp"

namespace facerig {


// This head's skin colour, for judging lips and brows against it.
struct SkinColour {
  Vec3 rgb = Vec3::Ones();  // per-channel median of the skin patches
  Gaussian3 model;          // of the patches, in skin_relative_colour space
  int samples = 0;
};
// Throws nothing: returns samples == 0 when the patches have no colour.
SkinColour estimate_skin_colour(const SearchContext& ctx, const VertexColours& colours, const TextureOptions& o);

// The colours the texture stage judges (the raw ones smoothed over
// TextureOptions::smooth_rings) and this head's skin colour among them:
// detection and training both start here, so trained models see colours
// prepared exactly as the ones they are later applied to.
struct HeadColours {
  VertexColours colours;
  SkinColour skin;
};
HeadColours head_colours(const SearchContext& ctx, const VertexColours& raw, const TextureOptions& o);

// Which class a vertex's colour falls in, and how sure: a mixture whose
// components are labelled with the class they stand for.
enum class ColourClass { skin, lips, brows, none };
struct ColourJudge {
  const VertexColours& colours;
  Vec3 skin_rgb;
  Mixture mixture;
  std::vector<ColourClass> labels;  // one per mixture component
  double margin;                    // log odds the winner must have over every other component

  Vec3 feature(int v) const { return skin_relative_colour(colours.rgb.row(v).transpose(), skin_rgb); }
  ColourClass judge(int v) const;  // none when no component wins by the margin
  double posterior(int v, ColourClass c) const;
  // Its mean over a set of vertices: the confidence of a feature found there.
  double mean_posterior(const std::vector<int>& vertices, ColourClass c) const;
};
// The head-wide judge: its own skin model against the trained lip and brow
// models, equal weights.
ColourJudge head_colour_judge(const VertexColours& colours, const SkinColour& skin, const TextureModels& models,
                              double margin);

struct TextureContext {
  const SearchContext& search;
  const ColourJudge& colour;
  const TextureOptions& options;
};

// One colour search (paper section 2.1 for texture): the region grown over
// the skin from `seed` within `q.radius`; over its seen vertices that `keep`
// accepts (the domain), a two-class mixture (this head's skin, the wanted
// class) is fitted to the colours the domain has, so the class takes this
// head's own shade; the vertices it judges `wanted` are cleaned by closing
// and opening over the domain and clustered as the geometric candidates are.
struct ColourSearch {
  GrownRegion region;
  std::vector<int> candidates;  // before morphology
  std::vector<int> members;     // after morphology
  std::vector<Cluster> clusters;
  Mixture mixture;              // the fitted skin (0) and class (1) models
  ColourClass wanted = ColourClass::none;
};
struct ColourQuery {
  ColourClass wanted;
  double radius;   // of the region, in head widths
  int open_rings;  // of the morphological opening
};
template <class Keep>
ColourSearch search_colour(const TextureContext& ctx, int seed, const ColourQuery& q, Keep&& keep);
// The part of search_colour that needs no template (it takes the domain).
ColourSearch search_colour_in(const TextureContext& ctx, GrownRegion region, const std::vector<int>& domain,
                              const ColourQuery& q);
template <class Keep>
ColourSearch search_colour(const TextureContext& ctx, int seed, const ColourQuery& q, Keep&& keep) {
  GrownRegion region = search_region(ctx.search, seed, q.radius, ctx.search.analysis.skin);
  std::vector<int> domain;
  for (int v : region.vertices)
    if (ctx.search.analysis.front[v] && keep(v)) domain.push_back(v);
  return search_colour_in(ctx, std::move(region), domain, q);
}

// Where a feature's colour gives way to the skin beside its contour vertex v
// (a member of `set`): on every edge from v to a neighbour outside the set,
// the point where the class's posterior falls through one half (linear
// along the edge), averaged. A painted or photographed border runs between
// vertices; this puts the landmark on it rather than on the last vertex
// inside. The point's vertex is the nearest of v and those neighbours.
LandmarkPoint border_point(const TextureContext& ctx, const ColourSearch& s, const std::vector<char>& set, int v,
                           double confidence);

// Lip corners and centres from the red lip region below the nose, centred
// between the geometric mouth corners when they were found (`geometric`).
void find_lips(const TextureContext& ctx, const Landmarks& geometric, Landmarks& out);
// Inner and outer brow ends above each eye.
void find_brows(const TextureContext& ctx, const Landmarks& geometric, Landmarks& out);

// The texture stage: skin model, lips, brows; every texture landmark missing
// with the reason when the mesh has no colour. `out` holds the geometric
// landmarks already; the mouth corners are then sharpened with the lip corners.
void find_texture_landmarks(const SearchContext& ctx, const VertexColours& colours, const TextureModels& models,
                            const TextureOptions& options, Landmarks& out);

}  // namespace facerig
