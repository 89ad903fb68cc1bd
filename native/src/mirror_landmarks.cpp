#include "facerig/mirror_landmarks.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "facerig/spatial_grid.hpp"

namespace facerig {

Vec3 reflect(const Vec3& p, const ExactMirror& m) { return p - 2 * (p - m.point).dot(m.normal) * m.normal; }

namespace {

constexpr int kSamples = 1000;
// A round that leaves more than this share of the misfit before it is not
// converging on a mirror plane.
constexpr double kConverging = 0.8;

}  // namespace

ExactMirror exact_mirror(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin, const HeadFrame& f,
                         double edge, double tolerance) {
  ExactMirror m;
  m.point = f.nose;
  m.normal = f.left;
  const std::vector<Vec3> points = positions(mesh, representatives(topo, skin));
  if (points.size() < 8 || !(edge > 0)) return m;
  const SpatialGrid grid(points, 2 * edge);
  // The first round looks at a tenth of the samples: most heads are not
  // mirror images, and that is plain from a few.
  const size_t fine = std::max<size_t>(1, points.size() / kSamples);
  const size_t coarse = std::max<size_t>(1, points.size() / (kSamples / 10));
  std::vector<double> misfit;
  double misfit_before = 0;
  // A few rounds of "mirror, pair with the nearest, refit the plane": the
  // frame's plane is within a fraction of an edge of the true one.
  for (int round = 0; round < 4; ++round) {
    Vec3 normal = Vec3::Zero(), middle = Vec3::Zero();
    int pairs = 0;
    misfit.clear();
    for (size_t i = 0; i < points.size(); i += round == 0 ? coarse : fine) {
      const int k = grid.nearest(reflect(points[i], m), 2 * edge);
      if (k < 0) {
        misfit.push_back(2.0);
        continue;
      }
      const Vec3& q = grid.point(k);
      misfit.push_back((reflect(points[i], m) - q).norm() / edge);
      const Vec3 across = points[i] - q;
      if (across.norm() > edge) normal += across.dot(m.normal) > 0 ? across : Vec3(-across);
      middle += 0.5 * (points[i] + q);
      ++pairs;
    }
    if (pairs == 0 || normal.norm() == 0) return m;
    m.normal = normal.normalized();
    m.point = middle / pairs;
    // (the misfit of the plane this round started from)
    std::nth_element(misfit.begin(), misfit.begin() + static_cast<long>(misfit.size() / 2), misfit.end());
    m.misfit = misfit[misfit.size() / 2];
    // A scan or an asymmetric model is off by about an edge, and refitting
    // does not bring it nearer: no need to refine further. (A mirrored
    // head's misfit fell tenfold a round on the shared heads, from at most
    // 0.13 edges; the scan's and ICT samples' stayed at 0.3-0.5.)
    if (m.misfit > 10 * tolerance || (round > 0 && m.misfit > tolerance && m.misfit > kConverging * misfit_before))
      break;
    misfit_before = m.misfit;
  }
  m.found = m.misfit < tolerance;
  if (m.normal.dot(f.left) < 0) m.normal = -m.normal;
  return m;
}

Landmarks with_eye_corners(const Landmarks& l, const HeadFrame& f, std::vector<std::string>& notes) {
  struct Eye {
    Landmark inner, outer;
    const char* name;
  };
  const Eye eyes[2] = {{Landmark::eye_inner_L, Landmark::eye_outer_L, "left"},
                       {Landmark::eye_inner_R, Landmark::eye_outer_R, "right"}};
  auto whole = [&](const Eye& e) {
    return l[e.inner].found && l[e.outer].found &&
           (l[e.inner].position - l[e.outer].position).norm() >= kLeastEyeWidth * f.width;
  };
  ExactMirror mid_plane;  // the frame's
  mid_plane.point = f.nose;
  mid_plane.normal = f.left;
  Landmarks out = l;
  for (int side = 0; side < 2; ++side) {
    const Eye &eye = eyes[side], &other = eyes[1 - side];
    if (whole(eye) || !whole(other)) continue;
    for (const auto& [to, from] : {std::pair{eye.inner, other.inner}, std::pair{eye.outer, other.outer}}) {
      out[to] = estimated_at(reflect(l[from].position, mid_plane));
    }
    notes.push_back(std::string("the ") + eye.name + " eye's corners were mirrored from the " + other.name +
                    " eye's (missing, or found closer together than " +
                    std::to_string(static_cast<int>(100 * kLeastEyeWidth)) + " % of the head's width)");
  }
  return out;
}

Landmarks mirror_averaged(const Landmarks& l, const ExactMirror& m) {
  Landmarks out = l;
  const std::pair<Landmark, Landmark> pairs[] = {
      {Landmark::mouth_corner_L, Landmark::mouth_corner_R}, {Landmark::eye_outer_L, Landmark::eye_outer_R},
      {Landmark::eye_inner_L, Landmark::eye_inner_R},       {Landmark::nose_wing_L, Landmark::nose_wing_R},
      {Landmark::ear_root_L, Landmark::ear_root_R},         {Landmark::jaw_hinge_L, Landmark::jaw_hinge_R},
      {Landmark::brow_inner_L, Landmark::brow_inner_R},     {Landmark::brow_outer_L, Landmark::brow_outer_R},
      {Landmark::lip_corner_L, Landmark::lip_corner_R}};
  for (const auto& [a, b] : pairs) {
    const LandmarkPoint &pa = l[a], &pb = l[b];
    if (!pa.found && !pb.found) continue;
    const Vec3 left = pa.found && pb.found ? Vec3(0.5 * (pa.position + reflect(pb.position, m)))
                      : pa.found           ? pa.position
                                           : reflect(pb.position, m);
    for (const auto& [k, p] : {std::pair{a, left}, std::pair{b, reflect(left, m)}}) {
      LandmarkPoint& o = out[k];
      if (!o.found) o.reason = "mirrored from the other side";
      o.found = true;
      o.position = p;
    }
  }
  for (Landmark k : {Landmark::nose_tip, Landmark::lip_upper_center, Landmark::lip_lower_center})
    if (out[k].found) out[k].position -= (out[k].position - m.point).dot(m.normal) * m.normal;
  return out;
}

HeadFrame mirrored_frame(const HeadFrame& f, const ExactMirror& m) {
  HeadFrame out = f;
  out.left = m.normal;
  out.up = (f.up - f.up.dot(m.normal) * m.normal).normalized();
  out.front = out.left.cross(out.up);  // left = up x front
  out.nose = f.nose - (f.nose - m.point).dot(m.normal) * m.normal;
  return out;
}

}  // namespace facerig
