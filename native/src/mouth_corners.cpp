// Mouth corners: the ends of the mouth line. The line where the lips meet is
// a concave fold crossing the midline below the nose; its cluster's extremes
// along the left axis are the corners.
#include <cmath>

#include "facerig/features.hpp"

namespace facerig {

void find_mouth_corners(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  const auto& front = ctx.analysis.front;
  const int seed = place_seed(ctx, 0.0, o.mouth_seed_y * ctx.unit(), front);
  const GrownRegion region = search_region(ctx, seed, o.mouth_radius, ctx.analysis.skin);
  const std::vector<int> cand = geometric_candidates(ctx, region, o.candidate_quantile, front);
  const auto clusters = cluster_in_region(ctx, region, cand);
  // The mouth line crosses the midline; folds beside it (nasolabial, chin) do not.
  const Cluster* mouth = nullptr;
  for (const auto& c : clusters) {
    bool crosses = false;
    for (int v : c.members) crosses |= std::abs(ctx.local(v).x()) < 0.03 * ctx.unit();
    if (crosses) { mouth = &c; break; }
  }
  if (!mouth) {
    out[Landmark::mouth_corner_L] = out[Landmark::mouth_corner_R] = missing("no mouth line found below the nose");
    return;
  }
  trace(ctx, "mouth", region, cand, mouth->members);
  int left = mouth->members.front(), right = left;
  for (int v : mouth->members) {
    if (ctx.local(v).x() > ctx.local(left).x()) left = v;
    if (ctx.local(v).x() < ctx.local(right).x()) right = v;
  }
  const double share = double(mouth->members.size()) / double(cand.size());
  out[Landmark::mouth_corner_L] = point_at(ctx.mesh, left, share);
  out[Landmark::mouth_corner_R] = point_at(ctx.mesh, right, share);
}

}  // namespace facerig
