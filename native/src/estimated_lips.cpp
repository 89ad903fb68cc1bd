#include "facerig/estimated_lips.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "facerig/radial_rays.hpp"

namespace facerig {
namespace {

// All in head widths W, frame-local, from the mouth corners' middle. Fitted
// to 100 untextured ICT identities (ict_sample.py --seed 9000) and checked
// on the shared scan, the MediaPipe mask and the sample head.
constexpr double kStep = 0.0025;                      // between the profile's rays
constexpr double kProfileUp = 0.13, kProfileDown = 0.12;  // its extent
// The slit at the midline lies within these of the corners' height (ICT: a
// slit curving up to 0.03 above the corners, and down as far).
constexpr double kSlitUp = 0.06, kSlitDown = 0.05;
// The slit is a crease, narrower than the sulci above and below the lips
// (under the nose, above the chin): its depth is measured against the
// profile within this either side. Measured over each lip's whole reach,
// the nose's base or the chin's groove took the slit on 3 of 40 ICT heads.
constexpr double kCrease = 0.015;
// ... and it is at least this deep there (the 100 heads' shallowest 0.006):
// on smooth skin, rounding makes a crease of nothing.
constexpr double kLeastDepth = 0.002;
constexpr double kLipReach = 0.06;  // each lip's crest within this of the slit
// The red lip's border lies beyond the crest (the most forward point) by
// (ICT mean and sd; the scan, MediaPipe and the sample head): upper 0.009,
// 0.006 (0.000, -0.001, 0.003); lower 0.016, 0.008 (-0.005, 0.028, 0.025).
constexpr double kUpperBorder = 0.006, kLowerBorder = 0.016;
constexpr double kRayDepth = 0.5;  // the rays start this far behind the corners
// The profile runs this far beside the midline, not on it: a mirrored
// mesh's seam runs along the midline's edges, where a ray could slip between
// two triangles. (The misses first seen there, two rays in three on ICT's
// heads, were RadialRays' bin overflow, since mended; on the midline itself
// every ray met skin on six heads, ICT, MakeHuman, the scan, the mask, the
// sample head.)
constexpr double kAside = 0.002;

struct Sample {
  double y = 0, z = -HUGE_VAL;  // frame-local; z = -inf where the ray met no skin (an open mouth)
  Vec3 at = Vec3::Zero();
};

// The highest z among the samples with y in (lo, hi], and which; none when no sample there met skin.
std::optional<size_t> crest(const std::vector<Sample>& p, double lo, double hi) {
  std::optional<size_t> best;
  for (size_t i = 0; i < p.size(); ++i)
    if (p[i].y > lo && p[i].y <= hi && std::isfinite(p[i].z) && (!best || p[i].z > p[*best].z)) best = i;
  return best;
}

// The sample that met skin nearest height y.
std::optional<size_t> nearest(const std::vector<Sample>& p, double y) {
  std::optional<size_t> best;
  for (size_t i = 0; i < p.size(); ++i)
    if (std::isfinite(p[i].z) && (!best || std::abs(p[i].y - y) < std::abs(p[*best].y - y))) best = i;
  return best;
}

}  // namespace

Landmarks with_estimated_lips(const Mesh& mesh, const std::vector<char>& skin, const Landmarks& l,
                              const HeadFrame& f, std::vector<std::string>& notes) {
  const bool need_upper = !l[Landmark::lip_upper_center].found, need_lower = !l[Landmark::lip_lower_center].found;
  if (!need_upper && !need_lower) return l;
  const double w = f.width;
  const Vec3 mouth =
      0.5 * (f.local(l[Landmark::mouth_corner_L].position) + f.local(l[Landmark::mouth_corner_R].position)) / w;
  const Vec3 origin = f.world(w * Vec3(kAside, mouth.y(), mouth.z() - kRayDepth));
  std::vector<Vec3> directions;
  std::vector<Sample> profile;  // (a ray that meets skin gives its sample the hit's own height)
  for (double y = mouth.y() + kProfileUp; y >= mouth.y() - kProfileDown; y -= kStep) {
    profile.emplace_back().y = y;
    directions.push_back((f.world(w * Vec3(kAside, y, mouth.z())) - origin).normalized());
  }
  const RadialRays rays(origin, f.up, f.front, mesh.vertices, triangles_within(mesh, skin), directions);
  for (size_t i = 0; i < directions.size(); ++i) {
    if (const std::optional<RadialHit> hit = rays.outermost(directions[i])) {
      profile[i].at = origin + hit->distance * directions[i];
      const Vec3 q = f.local(profile[i].at) / w;
      profile[i].y = q.y();
      profile[i].z = q.z();
    }
  }
  // The slit: the deepest crease (against the profile within kCrease either
  // side) near the corners' height; of a run of rays through an open mouth,
  // the middle one.
  double deepest = kLeastDepth;
  std::vector<size_t> slits;
  for (size_t i = 0; i < profile.size(); ++i) {
    const double y = profile[i].y;
    if (y > mouth.y() + kSlitUp || y < mouth.y() - kSlitDown) continue;
    const std::optional<size_t> above = crest(profile, y, y + kCrease), below = crest(profile, y - kCrease, y - 1e-12);
    if (!above || !below) continue;
    const double depth = std::min(profile[*above].z, profile[*below].z) - profile[i].z;
    if (depth > deepest) deepest = depth, slits.clear();
    if (depth == deepest) slits.push_back(i);
  }
  if (slits.empty()) return l;
  const double slit = profile[slits[slits.size() / 2]].y;
  const std::optional<size_t> upper = crest(profile, slit, slit + kLipReach);
  const std::optional<size_t> lower = crest(profile, slit - kLipReach, slit - 1e-12);
  if (!upper || !lower) return l;
  Landmarks out = l;
  auto put = [&](Landmark k, double y, const char* how) {
    out[k] = estimated_at(profile[*nearest(profile, y)].at);
    notes.push_back(std::string(landmark_name(k)) + ": estimated on the skin, " + how + " on the midline");
  };
  if (need_upper) put(Landmark::lip_upper_center, profile[*upper].y + kUpperBorder, "above the upper lip's crest");
  if (need_lower) put(Landmark::lip_lower_center, profile[*lower].y - kLowerBorder, "below the lower lip's crest");
  return out;
}

}  // namespace facerig
