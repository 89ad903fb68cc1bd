// Nose tip and wings. The tip is the frame's origin: the most forward skin
// vertex once the head is levelled. A wing (alare) is the most lateral point
// of the nostril, where the alar groove folds the nose into the cheek.
#include "facerig/features.hpp"

namespace facerig {

void find_nose(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  const auto& front = ctx.analysis.front;
  out[Landmark::nose_tip] = point_at(ctx.mesh, ctx.frame().nose_vertex, 1.0);
  for (int side : {+1, -1}) {
    const Landmark wing = side > 0 ? Landmark::nose_wing_L : Landmark::nose_wing_R;
    const int seed = place_seed(ctx, side * o.nose_wing_seed_x * ctx.unit(), o.nose_wing_seed_y * ctx.unit(), front);
    const GrownRegion region = search_region(ctx, seed, o.nose_wing_radius, ctx.analysis.skin);
    const std::vector<int> cand = geometric_candidates(ctx, region, o.candidate_quantile, front);
    const auto clusters = cluster_in_region(ctx, region, cand);
    if (clusters.empty()) {
      out[wing] = missing("no nose wing found beside the nose tip");
      continue;
    }
    const Cluster& c = clusters.front();
    trace(ctx, side > 0 ? "nose_wing_L" : "nose_wing_R", region, cand, c.members);
    // The alar groove runs from the wing's widest point down to the lip; the
    // landmark is the widest point.
    int widest = c.members.front();
    for (int v : c.members)
      if (side * ctx.local(v).x() > side * ctx.local(widest).x()) widest = v;
    out[wing] = point_at(ctx.mesh, widest, double(c.members.size()) / double(cand.size()));
  }
}

}  // namespace facerig
