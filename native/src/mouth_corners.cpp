// Mouth corners: the ends of the mouth line. The line where the lips meet is
// a concave fold crossing the midline below the nose; its cluster's extremes
// along the left axis are the corners.
#include <cmath>

#include "facerig/features.hpp"

namespace facerig {

void find_mouth_corners(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  const FeatureSearch s = search_front(ctx, 0.0, o.mouth_seed_y, o.mouth_radius, o.candidate_quantile);
  // The mouth line crosses the midline; folds beside it (nasolabial, chin) do not.
  const Cluster* mouth = nullptr;
  for (const auto& c : s.clusters) {
    bool crosses = false;
    for (int v : c.members) crosses |= std::abs(ctx.local(v).x()) < 0.03 * ctx.unit();
    if (crosses) { mouth = &c; break; }
  }
  if (!mouth) {
    out[Landmark::mouth_corner_L] = out[Landmark::mouth_corner_R] = missing("no mouth line found below the nose");
    return;
  }
  trace(ctx, "mouth", s.region, s.candidates, mouth->members);
  int left = mouth->members.front(), right = left;
  for (int v : mouth->members) {
    if (ctx.local(v).x() > ctx.local(left).x()) left = v;
    if (ctx.local(v).x() < ctx.local(right).x()) right = v;
  }
  const double share = double(mouth->members.size()) / double(s.candidates.size());
  out[Landmark::mouth_corner_L] = point_at(ctx.mesh, left, share);
  out[Landmark::mouth_corner_R] = point_at(ctx.mesh, right, share);
}

}  // namespace facerig
