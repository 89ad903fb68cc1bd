// Eye corners: the two ends of the eye opening. The opening (lid margins,
// or the slit of a closed eye) is where the surface folds fastest around the
// eye seed; the widest horizontal run of such clusters is the opening and its
// extremes along the left axis are the inner and outer corners.
#include "facerig/features.hpp"

namespace facerig {

void find_eye_corners(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  for (int side : {+1, -1}) {
    const Landmark inner = side > 0 ? Landmark::eye_inner_L : Landmark::eye_inner_R;
    const Landmark outer = side > 0 ? Landmark::eye_outer_L : Landmark::eye_outer_R;
    const FeatureSearch s = search_front(ctx, side * o.eye_seed_x, o.eye_seed_y, o.eye_radius, o.eye_quantile);
    if (s.clusters.empty()) {
      out[inner] = out[outer] = missing("no eye opening found near the eye seed");
      continue;
    }
    const std::vector<int> eye = widest_slit(ctx, s.region, s.clusters);
    trace(ctx, side > 0 ? "eye_L" : "eye_R", s.region, s.candidates, eye);
    int in = eye.front(), ou = in;
    for (int v : eye) {
      if (side * ctx.local(v).x() < side * ctx.local(in).x()) in = v;
      if (side * ctx.local(v).x() > side * ctx.local(ou).x()) ou = v;
    }
    const double share = double(eye.size()) / double(s.candidates.size());
    out[inner] = point_at(ctx.mesh, in, share);
    out[outer] = point_at(ctx.mesh, ou, share);
  }
}

}  // namespace facerig
