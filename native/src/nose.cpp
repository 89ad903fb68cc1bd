// Nose tip and wings. The tip is the frame's origin: the most forward skin
// vertex once the head is levelled. A wing (alare) is the most lateral point
// of the nostril, where the alar groove folds the nose into the cheek.
#include <cmath>

#include "facerig/features.hpp"

namespace facerig {

void find_nose(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  const auto& front = ctx.analysis.front;
  out[Landmark::nose_tip] = point_at(ctx.mesh, ctx.frame().nose_vertex, 1.0);
  for (int side : {+1, -1}) {
    const Landmark wing = side > 0 ? Landmark::nose_wing_L : Landmark::nose_wing_R;
    const FeatureSearch s =
        search_front(ctx, side * o.nose_wing_seed_x, o.nose_wing_seed_y, o.nose_wing_radius, o.candidate_quantile);
    if (s.clusters.empty()) {
      out[wing] = missing("no nose wing found beside the nose tip");
      continue;
    }
    const Cluster& c = s.clusters.front();
    trace(ctx, side > 0 ? "nose_wing_L" : "nose_wing_R", s.region, s.candidates, c.members);
    // The alar groove arcs around the wing and runs on down and out along the
    // lip; the landmark is the widest point of the arc, so only the groove
    // at the wing's height counts.
    int widest = -1;
    for (int v : c.members) {
      const Vec3 l = ctx.local(v);
      if (l.y() < o.nose_wing_low * ctx.unit() || l.y() > o.nose_wing_high * ctx.unit()) continue;
      if (widest < 0 || side * l.x() > side * ctx.local(widest).x()) widest = v;
    }
    if (widest < 0) widest = member_nearest_centroid(ctx.mesh.vertices, c);
    // That is the bottom of the groove; the alare is on the wing's rim just
    // medial to it: the seen vertex there that is frontmost and most lateral
    // (frontmost alone drifted ~1 % of the width medially and forwards).
    const Vec3 g = ctx.local(widest);
    int alare = widest;
    for (int v : s.region.vertices) {
      const Vec3 l = ctx.local(v);
      const bool medial = side * (l.x() - g.x()) <= 0;
      if (!front[v] || !medial || distance_2d(l.x() - g.x(), l.y() - g.y()) > o.nose_wing_rim * ctx.unit()) continue;
      auto score = [&](const Vec3& q) { return q.z() + o.nose_wing_lateral * side * q.x(); };
      if (score(l) > score(ctx.local(alare))) alare = v;
    }
    out[wing] = point_at(ctx.mesh, alare, double(c.members.size()) / double(s.candidates.size()));
  }
}

}  // namespace facerig
