// Eye corners: the two ends of the eye opening. The opening (lid margins,
// or the slit of a closed eye) is where the surface folds fastest around the
// eye seed; the widest horizontal run of such clusters is the opening and its
// extremes along the left axis, near its mid-line, are the inner and outer
// corners.
#include <cmath>

#include "facerig/features.hpp"

namespace facerig {
namespace {

// The slit's vertices within `band` of its mid-line (height as a straight
// function of x across the eye, least squares), or all of them when none
// is. The corners are where the lid margins meet on that line; the lid
// crease and lashes that the fold search also finds run on up and out
// beyond the outer corner (ICT: 3-8 % IOD above and outside it).
std::vector<int> near_mid_line(const SearchContext& ctx, const std::vector<int>& slit, double band) {
  if (slit.size() < 3) return slit;
  const Eigen::Vector2d line = fit_line(ctx, slit);
  std::vector<int> out;
  for (int v : slit) {
    const Vec3 l = ctx.local(v);
    if (std::abs(l.y() - (line[0] + line[1] * l.x())) < band) out.push_back(v);
  }
  return out.empty() ? slit : out;
}

}  // namespace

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
    const std::vector<int> ends = near_mid_line(ctx, eye, o.eye_corner_band * ctx.unit());
    int in = ends.front(), ou = in;
    for (int v : ends) {
      if (side * ctx.local(v).x() < side * ctx.local(in).x()) in = v;
      if (side * ctx.local(v).x() > side * ctx.local(ou).x()) ou = v;
    }
    const double share = double(eye.size()) / double(s.candidates.size());
    out[inner] = point_at(ctx.mesh, in, share);
    out[outer] = point_at(ctx.mesh, ou, share);
  }
}

}  // namespace facerig
