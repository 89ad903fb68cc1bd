// Nose tip and wings. The tip is the frame's origin: the most forward skin
// vertex once the head is levelled. A wing (alare) is the most lateral point
// of the wing, just in front of the alar groove that folds the nose into the
// cheek.
#include <algorithm>

#include "facerig/features.hpp"

namespace facerig {

namespace {

// The alare: where the wing's side faces most squarely outwards, at the
// wing's height (the folds found beside the tip only say there is a wing
// there). The wing's side stands almost square to the cheek; the groove
// behind it and the cheek beyond face forwards, and what lies hidden behind
// the wing (the groove's back wall) is left out. Along the wing's side the
// normal barely changes, so the point is the centre of the seen vertices
// facing within about 30 degrees of the most outward one, weighted by how
// far they are past that (the single most outward vertex jumped by a few
// per cent IOD with the faces' winding or triangulation). The widest point
// of the groove moved onto the rim, this used to be, missed by 5-12 % IOD
// where the groove's arc ran on into the cheek or was only the crease above
// the nostril. Normals count the way the nose tip's faces the front, so a
// mesh wound inside out gives the same point.
int alare(const SearchContext& ctx, const GrownRegion& region, const Cluster& folds, int side) {
  const auto& o = ctx.options;
  const auto& normals = ctx.analysis.fields.normals;
  const bool outwards = normals.row(ctx.frame().nose_vertex).dot(ctx.frame().front) >= 0;
  const Vec3 out = (outwards ? side : -side) * ctx.frame().left;
  std::vector<int> side_of_wing;  // seen, at the wing's height
  double most = -1;
  for (int v : region.vertices) {
    const double y = ctx.local(v).y();
    if (!ctx.analysis.front[v] || y < o.nose_wing_low * ctx.unit() || y > o.nose_wing_high * ctx.unit()) continue;
    side_of_wing.push_back(v);
    most = std::max(most, normals.row(v).dot(out));
  }
  Cluster around{region.vertices, Vec3::Zero()};
  double total = 0;
  for (int v : side_of_wing) {
    const double w = normals.row(v).dot(out) - o.nose_wing_facing * most;
    if (w > 0) around.centroid += w * ctx.mesh.vertices.row(v).transpose(), total += w;
  }
  if (!(total > 0)) return member_nearest_centroid(ctx.mesh.vertices, folds);
  around.centroid /= total;
  return member_nearest_centroid(ctx.mesh.vertices, around);
}

}  // namespace

void find_nose(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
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
    out[wing] = point_at(ctx.mesh, alare(ctx, s.region, c, side), double(c.members.size()) / double(s.candidates.size()));
  }
}

}  // namespace facerig
