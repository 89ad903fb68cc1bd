// Mouth corners: the ends of the mouth line. The line where the lips meet is
// a concave fold crossing the midline below the nose; its clusters'
// extremes along the left axis are the corners.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "facerig/features.hpp"

namespace facerig {

void find_mouth_corners(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  const FeatureSearch s = search_front(ctx, 0.0, o.mouth_seed_y, o.mouth_radius, o.candidate_quantile);
  // The mouth line crosses the midline; folds beside it (nasolabial, chin)
  // do not. It is the crossing cluster with the clusters along its line, as
  // an eye's slit is: the crossing piece alone put ICT 7607's left corner
  // 12.5 % IOD inwards and 7821's 16.5 %. Where its middle folds too little
  // (a coarse mask's closed lips, under a little noise) it comes in two
  // halves, one each side at one height, their inner ends no further apart
  // than a slit's gap: those together are the line. (The mask, jittered by
  // 0.03 % of its size, lost its middle vertex, and the corners went to a
  // fold under the nose, 44 % IOD away.)
  struct Extent {
    double lo = 1e300, hi = -1e300, bottom = 1e300, top = -1e300, inner = 1e300;
  };
  auto extent = [&](const Cluster& c) {
    Extent e;
    for (int v : c.members) {
      const Vec3 l = ctx.local(v);
      e.lo = std::min(e.lo, l.x()), e.hi = std::max(e.hi, l.x());
      e.bottom = std::min(e.bottom, l.y()), e.top = std::max(e.top, l.y());
      e.inner = std::min(e.inner, std::abs(l.x()));
    }
    return e;
  };
  std::vector<Extent> extents;
  for (const Cluster& c : s.clusters) extents.push_back(extent(c));
  std::optional<double> gap;  // (only where the halves are looked for)
  std::vector<int> mouth;
  for (size_t i = 0; i < s.clusters.size() && mouth.empty(); ++i) {
    const Extent& a = extents[i];
    if (a.inner < 0.03 * ctx.unit()) {
      mouth = slit_from(ctx, s.region, s.clusters, i);
      break;
    }
    for (size_t j = i + 1; j < s.clusters.size() && mouth.empty(); ++j) {
      const Extent& b = extents[j];
      const bool halves = (a.hi < 0) != (b.hi < 0) && a.lo * a.hi > 0 && b.lo * b.hi > 0;
      if (!halves || a.bottom > b.top || b.bottom > a.top) continue;
      if (!gap) gap = slit_gap(ctx, s.region);
      if (a.inner + b.inner > *gap) continue;
      mouth = s.clusters[i].members;
      mouth.insert(mouth.end(), s.clusters[j].members.begin(), s.clusters[j].members.end());
    }
  }
  if (mouth.empty()) {
    out[Landmark::mouth_corner_L] = out[Landmark::mouth_corner_R] = missing("no mouth line found below the nose");
    return;
  }
  trace(ctx, "mouth", s.region, s.candidates, mouth);
  int left = mouth.front(), right = left;
  for (int v : mouth) {
    if (ctx.local(v).x() > ctx.local(left).x()) left = v;
    if (ctx.local(v).x() < ctx.local(right).x()) right = v;
  }
  const double share = double(mouth.size()) / double(s.candidates.size());
  out[Landmark::mouth_corner_L] = point_at(ctx.mesh, left, share);
  out[Landmark::mouth_corner_R] = point_at(ctx.mesh, right, share);
}

}  // namespace facerig
