// Lips: the red region around the mouth. Its contour's ends along the left
// axis are the lip corners; where the contour crosses the midline, its top
// is the upper lip's outer border and its bottom the lower lip's.
#include <cmath>

#include "facerig/morphology.hpp"
#include "facerig/texture_landmarks.hpp"

namespace facerig {
namespace {

Vec3 mouth_centre(const SearchContext& s, const Landmarks& g) {
  const auto& l = g[Landmark::mouth_corner_L];
  const auto& r = g[Landmark::mouth_corner_R];
  if (l.found && r.found) return s.frame().local(0.5 * (l.position + r.position));
  return {0.0, s.options.mouth_seed_y * s.unit(), 0.0};
}

// The outer border's vertex on the midline, on the upper (side +1) or lower
// (-1) lip: of the contour within `band` of the midline, the outermost layer
// (within a third of the band of the extreme height, so not the mouth
// slit's edge), and of that the vertex nearest the midline, because the
// upper border dips there (Cupid's bow) and its highest points lie to the
// sides. -1 when the contour does not come near the midline.
int midline_border(const SearchContext& s, const std::vector<int>& edge, double band, int side) {
  double extreme = -1e300;
  for (int v : edge)
    if (std::abs(s.local(v).x()) < band) extreme = std::max(extreme, side * s.local(v).y());
  int best = -1;
  for (int v : edge) {
    const Vec3 l = s.local(v);
    if (std::abs(l.x()) >= band || side * l.y() < extreme - band / 3) continue;
    if (best < 0 || std::abs(l.x()) < std::abs(s.local(best).x())) best = v;
  }
  return best;
}

}  // namespace

void find_lips(const TextureContext& ctx, const Landmarks& geometric, Landmarks& out) {
  const SearchContext& s = ctx.search;
  const auto& o = ctx.options;
  const Landmark names[] = {Landmark::lip_corner_L, Landmark::lip_corner_R, Landmark::lip_upper_center,
                            Landmark::lip_lower_center};
  const Vec3 centre = mouth_centre(s, geometric);
  const int seed = place_seed(s, centre.x(), centre.y(), s.analysis.front);
  const ColourSearch cs = search_colour(ctx, seed, {ColourClass::lips, o.lip_radius, static_cast<int>(o.lip_open_rings)},
                                         [](int) { return true; });
  // The lips cross the midline; a blush or a shadow beside them does not.
  const double band = o.midline_band * s.unit();
  const Cluster* lips = nullptr;
  for (const auto& c : cs.clusters) {
    bool crosses = false;
    for (int v : c.members) crosses |= std::abs(s.local(v).x()) < band;
    if (crosses) { lips = &c; break; }
  }
  if (!lips) {
    for (Landmark l : names) out[l] = missing("no lip-coloured region found around the mouth");
    return;
  }
  trace(s, "lips", cs.region, cs.candidates, lips->members);
  std::vector<char> set(s.analysis.topology.vertex_count(), 0);
  for (int v : lips->members) set[v] = 1;
  const std::vector<int> edge = contour(s.analysis.topology, lips->members, set);
  int left = edge.front(), right = left;
  for (int v : edge) {
    if (s.local(v).x() > s.local(left).x()) left = v;
    if (s.local(v).x() < s.local(right).x()) right = v;
  }
  const int top = midline_border(s, edge, band, +1), bottom = midline_border(s, edge, band, -1);
  const double confidence = ctx.colour.mean_posterior(lips->members, ColourClass::lips);
  out[Landmark::lip_corner_L] = border_point(ctx, cs, set, left, confidence);
  out[Landmark::lip_corner_R] = border_point(ctx, cs, set, right, confidence);
  if (top < 0) {
    out[Landmark::lip_upper_center] = out[Landmark::lip_lower_center] =
        missing("the lip contour does not cross the midline");
    return;
  }
  out[Landmark::lip_upper_center] = border_point(ctx, cs, set, top, confidence);
  out[Landmark::lip_lower_center] = border_point(ctx, cs, set, bottom, confidence);
}

}  // namespace facerig
