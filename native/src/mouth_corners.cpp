// Mouth corners: the ends of the mouth line. The line where the lips meet is
// a concave fold crossing the midline below the nose; its clusters'
// extremes along the left axis are the corners.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "facerig/features.hpp"

namespace facerig {

// A first line narrower than this share of the widest is not the mouth.
constexpr double kMuchNarrower = 2.0 / 3.0;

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
  auto extent = [&](const std::vector<int>& members) {
    Extent e;
    for (int v : members) {
      const Vec3 l = ctx.local(v);
      e.lo = std::min(e.lo, l.x()), e.hi = std::max(e.hi, l.x());
      e.bottom = std::min(e.bottom, l.y()), e.top = std::max(e.top, l.y());
      e.inner = std::min(e.inner, std::abs(l.x()));
    }
    return e;
  };
  std::vector<Extent> extents;
  for (const Cluster& c : s.clusters) extents.push_back(extent(c.members));
  // The lines that qualify, their clusters largest first. The first is the
  // mouth unless another is much wider: the fold under the nose and the
  // upper lip's rim cross the midline too, and on ICT 9000_47 and 10191,
  // whose mouth lines came in halves, they took the corners 24-30 % IOD in
  // and up. (Taking the widest always moved corners that were right by 1-3
  // % IOD, textured 7607's by 3: a line gathered along the mouth's can
  // reach past its corners.)
  std::optional<double> gap;  // (only where the halves are looked for)
  std::vector<std::vector<int>> lines;
  for (size_t i = 0; i < s.clusters.size(); ++i) {
    const Extent& a = extents[i];
    if (a.inner < 0.03 * ctx.unit()) {
      lines.push_back(slit_from(ctx, s.region, s.clusters, i));
      continue;
    }
    for (size_t j = i + 1; j < s.clusters.size(); ++j) {
      const Extent& b = extents[j];
      const bool halves = (a.hi < 0) != (b.hi < 0) && a.lo * a.hi > 0 && b.lo * b.hi > 0;
      if (!halves || a.bottom > b.top || b.bottom > a.top) continue;
      if (!gap) gap = slit_gap(ctx, s.region);
      if (a.inner + b.inner > *gap) continue;
      lines.push_back(s.clusters[i].members);
      lines.back().insert(lines.back().end(), s.clusters[j].members.begin(), s.clusters[j].members.end());
    }
  }
  std::vector<double> widths;
  for (const std::vector<int>& line : lines) {
    const Extent e = extent(line);
    widths.push_back(e.hi - e.lo);
  }
  std::vector<int> mouth;
  if (!lines.empty()) {
    const size_t widest = static_cast<size_t>(std::max_element(widths.begin(), widths.end()) - widths.begin());
    mouth = std::move(lines[widths[0] < kMuchNarrower * widths[widest] ? widest : 0]);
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
