// Eye corners: the two ends of the eye opening. The opening (lid margins,
// or the slit of a closed eye) is where the surface folds fastest around the
// eye seed; the widest horizontal run of such clusters, with the pieces round
// its ring, is the opening and its extremes along the left axis, near its
// mid-line, are the inner and outer corners.
#include <algorithm>
#include <cmath>
#include <vector>

#include "facerig/features.hpp"
#include "facerig/spatial_grid.hpp"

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

// How far (x the head's width) a piece's mean height may lie from the
// opening's: the margins, not the brow or the cheek.
constexpr double kRingReach = 0.06;

// The slit joined with the other pieces round the opening's ring. On a
// coarse or decimated mesh the margins fold in short pieces, the upper ones
// above the lower, and a straight slit joins none of them (the sample head
// decimated to a quarter: the outer corners 22.6 % IOD in, on the end of
// the lower inner piece). A cluster whose nearest member lies within the
// slit's gap of the opening so far, and whose mean height lies within
// kRingReach of the opening's, is one of those pieces.
std::vector<int> with_ring_pieces(const SearchContext& ctx, const FeatureSearch& s, std::vector<int> eye) {
  const double gap = slit_gap(ctx, s.region), reach = kRingReach * ctx.unit();
  auto mean_height = [&](const std::vector<int>& members) {
    double sum = 0;
    for (int v : members) sum += ctx.local(v).y();
    return sum / double(members.size());
  };
  const double mid = mean_height(eye);
  std::vector<char> taken(s.clusters.size(), 0);
  for (size_t i = 0; i < s.clusters.size(); ++i)
    taken[i] = std::abs(mean_height(s.clusters[i].members) - mid) > reach ||
               std::find(eye.begin(), eye.end(), s.clusters[i].members.front()) != eye.end();
  for (bool grew = true; grew;) {
    grew = false;
    std::vector<Vec3> at;
    for (int v : eye) at.push_back(ctx.mesh.vertices.row(v).transpose());
    const SpatialGrid opening(std::move(at), gap);
    for (size_t i = 0; i < s.clusters.size(); ++i) {
      if (taken[i]) continue;
      const auto& members = s.clusters[i].members;
      const bool near = std::any_of(members.begin(), members.end(), [&](int v) {
        return opening.nearest(ctx.mesh.vertices.row(v).transpose(), gap) >= 0;
      });
      if (!near) continue;
      eye.insert(eye.end(), members.begin(), members.end());
      taken[i] = 1;
      grew = true;
    }
  }
  return eye;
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
    const std::vector<int> eye = with_ring_pieces(ctx, s, widest_slit(ctx, s.region, s.clusters));
    trace(ctx, side > 0 ? "eye_L" : "eye_R", s.region, s.candidates, eye);
    const std::vector<int> ends = near_mid_line(ctx, eye, o.eye_corner_band * ctx.unit());
    int in = ends.front(), ou = in;
    for (int v : ends) {
      if (side * ctx.local(v).x() < side * ctx.local(in).x()) in = v;
      if (side * ctx.local(v).x() > side * ctx.local(ou).x()) ou = v;
    }
    const double share = double(eye.size()) / double(s.candidates.size());
    if ((ctx.mesh.vertices.row(in) - ctx.mesh.vertices.row(ou)).norm() < kLeastEyeWidth * ctx.unit()) {
      out[inner] = out[outer] = missing("the eye opening found is too narrow for an eye (its ends lie together)");
      continue;
    }
    out[inner] = point_at(ctx.mesh, in, share);
    out[outer] = point_at(ctx.mesh, ou, share);
  }
}

}  // namespace facerig
