#include "facerig/estimated_brows.hpp"

#include <cmath>

#include "facerig/radial_rays.hpp"

namespace facerig {
namespace {

// A brow end beside and above its eye corner, in head widths: towards the
// subject's own side (the inner end lies nearer the midline, so negative),
// up, and (for the ray's aim only) forwards. The mean over 100 untextured
// ICT identities (ict_sample.py --seed 9000) of the reference brows against
// the detected corners: inner (-0.040, 0.114, 0.07), sd 0.008 and 0.014;
// outer (0.065, 0.099, -0.05), sd 0.014 and 0.018. Proportions of the eye's
// width or of the eye's height above the nose tip varied more (cv 0.16-0.23
// against 0.12-0.18). The shared scan's brows sit lower (up 0.072 and
// 0.049), the sample head's higher (0.147, 0.109).
struct BrowPlace {
  Landmark brow, corner;
  double across, up, forwards;
};
constexpr BrowPlace kPlaces[] = {
    {Landmark::brow_inner_L, Landmark::eye_inner_L, -0.035, 0.11, 0.07},
    {Landmark::brow_inner_R, Landmark::eye_inner_R, -0.035, 0.11, 0.07},
    {Landmark::brow_outer_L, Landmark::eye_outer_L, 0.065, 0.095, -0.05},
    {Landmark::brow_outer_R, Landmark::eye_outer_R, 0.065, 0.095, -0.05},
};
// The rays start this far (W) behind the eye corners: deep enough that
// from there the skin above the eyes faces the ray, not edge-on.
constexpr double kRayDepth = 0.5;
constexpr double kMidlineShare = 0.25;  // see usable_brow

const BrowPlace& place_of(Landmark brow) {
  for (const BrowPlace& p : kPlaces)
    if (p.brow == brow) return p;
  throw std::invalid_argument(std::string("not a brow landmark: ") + landmark_name(brow));
}

int side_of(Landmark brow) { return brow == Landmark::brow_inner_L || brow == Landmark::brow_outer_L ? 1 : -1; }

bool is_inner(Landmark brow) { return brow == Landmark::brow_inner_L || brow == Landmark::brow_inner_R; }

}  // namespace

Vec3 proportional_brow(const Landmarks& l, const HeadFrame& f, Landmark brow) {
  const BrowPlace& p = place_of(brow);
  return f.local(l[p.corner].position) + f.width * Vec3(side_of(brow) * p.across, p.up, p.forwards);
}

bool usable_brow(const Landmarks& l, const HeadFrame& f, Landmark brow) {
  if (!l[brow].found) return false;
  if (!is_inner(brow)) return true;
  const int s = side_of(brow);
  return s * f.local(l[brow].position).x() > kMidlineShare * s * f.local(l[place_of(brow).corner].position).x();
}

Landmarks with_estimated_brows(const Mesh& mesh, const std::vector<char>& skin, const Landmarks& l,
                               const HeadFrame& f, std::vector<std::string>& notes) {
  std::vector<Landmark> missing;
  std::vector<Vec3> places;  // frame-local
  double deepest = HUGE_VAL, height = 0;
  for (const BrowPlace& p : kPlaces) {
    const Vec3 corner = f.local(l[p.corner].position);
    deepest = std::min(deepest, corner.z());
    height += corner.y() / 4;
    if (usable_brow(l, f, p.brow)) continue;
    missing.push_back(p.brow);
    places.push_back(proportional_brow(l, f, p.brow));
  }
  if (missing.empty()) return l;
  const Vec3 origin = f.world(Vec3(0, height, deepest - kRayDepth * f.width));
  std::vector<Vec3> directions;
  for (const Vec3& q : places) directions.push_back((f.world(q) - origin).normalized());
  const RadialRays rays(origin, f.up, f.front, mesh.vertices, triangles_within(mesh, skin), directions);
  Landmarks out = l;
  for (size_t i = 0; i < missing.size(); ++i) {
    const std::optional<RadialHit> hit = rays.outermost(directions[i]);
    LandmarkPoint& p = out[missing[i]];
    const bool rejected = p.found;
    p = estimated_at(hit ? Vec3(origin + hit->distance * directions[i]) : f.world(places[i]));
    const char* corner = is_inner(missing[i]) ? "inner" : "outer";
    notes.push_back(std::string(landmark_name(missing[i])) + ": estimated " +
                    (hit ? "on the skin " : "(no skin there) ") + "above the " + corner + " eye corner" +
                    (rejected ? " (the one found lies on the midline)" : ""));
  }
  return out;
}

}  // namespace facerig
