// Eye corners: the two ends of the eye opening. The opening (lid margins,
// or the slit of a closed eye) is where the surface folds fastest around the
// eye seed; the widest horizontal run of such clusters is the opening and its
// extremes along the left axis are the inner and outer corners.
#include "facerig/features.hpp"

namespace facerig {

void find_eye_corners(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  const auto& front = ctx.analysis.front;
  for (int side : {+1, -1}) {
    const Landmark inner = side > 0 ? Landmark::eye_inner_L : Landmark::eye_inner_R;
    const Landmark outer = side > 0 ? Landmark::eye_outer_L : Landmark::eye_outer_R;
    const int seed = place_seed(ctx, side * o.eye_seed_x * ctx.unit(), o.eye_seed_y * ctx.unit(), front);
    const GrownRegion region = search_region(ctx, seed, o.eye_radius, ctx.analysis.skin);
    const std::vector<int> cand = geometric_candidates(ctx, region, o.eye_quantile, front);
    const auto clusters = cluster_in_region(ctx, region, cand);
    if (clusters.empty()) {
      out[inner] = out[outer] = missing("no eye opening found near the eye seed");
      continue;
    }
    const std::vector<int> eye = widest_slit(ctx, clusters);
    trace(ctx, side > 0 ? "eye_L" : "eye_R", region, cand, eye);
    int in = eye.front(), ou = in;
    for (int v : eye) {
      if (side * ctx.local(v).x() < side * ctx.local(in).x()) in = v;
      if (side * ctx.local(v).x() > side * ctx.local(ou).x()) ou = v;
    }
    const double share = double(eye.size()) / double(cand.size());
    out[inner] = point_at(ctx.mesh, in, share);
    out[outer] = point_at(ctx.mesh, ou, share);
  }
}

}  // namespace facerig
