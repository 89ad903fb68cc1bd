#include "facerig/frame.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "facerig/median.hpp"
#include "facerig/spatial_grid.hpp"
#include "facerig/surface_samples.hpp"
#include "facerig/symmetry.hpp"

namespace facerig {
namespace {

constexpr double kMinNoseProminence = 0.05;
constexpr double kPeakShare = 0.5;
// Tips of protrusion peaks this far apart (x the samples' rms radius) are
// different features, not one nose seen two ways.
constexpr double kOtherFeature = 0.15;
// Another feature's peak seen within this angle (radians) of the best
// one's direction rivals it for the nose (highest_rival). Lips and nose
// are seen 25-30 degrees apart.
constexpr double kRivalTurn = M_PI / 4;
// A tip this near an open edge (x rms: at least an edge's length, as a
// sample's nearest rim vertex can be, but no more than the most) lies on a
// rim; a nose tip is a centimetre (0.1) or more from the nostrils' and eyes'
// holes.
constexpr double kRimReach = 0.03, kMostRimReach = 0.06;

Vec3 row(const Mesh& m, int v) { return m.vertices.row(v).transpose(); }

// Which eighth of the circle (x, y) falls in, counted from the -x axis
// anticlockwise: floor((atan2(y, x) + pi) / (pi / 4)), without the atan2,
// which was a tenth of the frame's time.
int octant(double x, double y) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (y < 0) return x < 0 ? (ay < ax ? 0 : 1) : (ax < ay ? 2 : 3);
  return x >= 0 ? (ay < ax ? 4 : 5) : (ax < ay ? 6 : 7);
}

struct Protrusion {
  double score = -1;
  Vec3 tip = Vec3::Zero();
};

// Whether two protrusions' tips are different features (kOtherFeature).
bool other_features(const Protrusion& a, const Protrusion& b, double rms) {
  return (a.tip - b.tip).norm() > kOtherFeature * rms;
}

// How far the extreme point along d stands out of the surface around it,
// seen along d: the depth of an annulus around it, in the sector where it
// falls away least. A nose falls away in every direction by a centimetre or
// more; the round back of the skull by millimetres; a rim (an open neck, the
// edge of a face mask) has sectors with no surface at all and is rejected.
// A rim whose sectors all hold surface (a neck cut on a slant, seen from
// below: MakeHuman's head, once its vertices carry a little noise, scored it
// above the nose) still has its tip on the open edge, and is rejected too.
// `midline`: the samples near the mirror plane, where the tip must lie;
// `grid`: all the samples; `rim`: the skin's open-edge vertices, `rim_reach` as kRimReach.
struct Surroundings {
  const std::vector<Vec3>& midline;
  const SpatialGrid& grid;
  const SpatialGrid& rim;
  double rim_reach;
};
Protrusion protrusion(const Surroundings& around, const Vec3& d, double rms) {
  Protrusion best;
  double top = -1e300;
  for (const Vec3& p : around.midline)
    if (d.dot(p) > top) { top = d.dot(p); best.tip = p; }
  if (top == -1e300 || around.rim.nearest(best.tip, around.rim_reach) >= 0) return best;
  const Vec3 a = d.unitOrthogonal(), b = d.cross(a);
  constexpr int kSectors = 8;  // octant()
  std::vector<double> deficits[kSectors];
  std::vector<int> near;
  around.grid.within(best.tip, 0.35 * rms, near);
  for (int i : near) {
    const Vec3 q = around.grid.point(i) - best.tip;
    const double along = q.dot(d);
    const Vec3 side = q - along * d;
    const double lateral = side.norm();
    // Only the surface around the tip (the far side of the head also lies
    // at this lateral distance).
    if (lateral < 0.08 * rms || lateral > 0.2 * rms) continue;
    deficits[octant(side.dot(a), side.dot(b))].push_back(-along);
  }
  double least = 1e300;
  for (auto& sector : deficits) {
    if (sector.size() < 3) return best;
    least = std::min(least, median(sector));
  }
  best.score = least;
  return best;
}

// The directions in the plane of a and b along which something stands out
// most: each a local best of protrusion every 10 degrees (among the
// directions that see the same feature), then refined every
// 2.5 degrees around it; ordered by their score at 10 degrees, the best
// first. Only peaks within kPeakShare of the best at 10 degrees are kept
// (2.5 degrees gain a tenth or two at most).
struct Peak {
  Vec3 d;
  Protrusion p;
  double coarse;  // the score at 10 degrees
};
std::vector<Peak> protrusion_peaks(const Surroundings& around, const Vec3& a, const Vec3& b, double rms) {
  constexpr int kCoarse = 36;
  auto along = [&](double t) { return Vec3(std::cos(t) * a + std::sin(t) * b); };
  std::vector<Protrusion> coarse;
  for (int k = 0; k < kCoarse; ++k) coarse.push_back(protrusion(around, along(2 * M_PI * k / kCoarse), rms));
  double top = 0;
  for (const Protrusion& p : coarse) top = std::max(top, p.score);
  // A neighbour whose tip is another feature does not compete: a nose
  // seen from 10 degrees over a lip as far forward as it scores less than
  // the lip seen from the front, and yet it is the nose's best.
  auto beats = [&](int k, int other, bool tie) {
    const Protrusion &p = coarse[static_cast<size_t>(k)], &q = coarse[static_cast<size_t>((other + kCoarse) % kCoarse)];
    return other_features(p, q, rms) || (tie ? p.score >= q.score : p.score > q.score);
  };
  std::vector<Peak> peaks;
  for (int k = 0; k < kCoarse; ++k) {
    const double score = coarse[static_cast<size_t>(k)].score;
    if (score <= 0 || score < kPeakShare * top || !beats(k, k - 1, true) || !beats(k, k + 1, false)) continue;
    Peak peak{along(2 * M_PI * k / kCoarse), coarse[static_cast<size_t>(k)], score};
    for (int j = -3; j <= 3; ++j) {
      const Vec3 d = along(2 * M_PI * k / kCoarse + j * M_PI / 72);
      const Protrusion p = j ? protrusion(around, d, rms) : peak.p;
      if (p.score > peak.p.score) peak = {d, p, score};
    }
    peaks.push_back(peak);
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& x, const Peak& y) { return x.coarse > y.coarse; });
  return peaks;
}

// Surface width in a thin slab at height h (in the up direction) from the
// nose tip, counting only what lies less than `behind` behind the tip: a
// face leaning back tilts the slab, and behind the ears a tilted slab would
// reach the skull's widest part from below.
double width_at(const std::vector<Vec3>& pts, const Vec3& nose, const Vec3& up, const Vec3& left, double h,
                double slab, double behind) {
  const Vec3 front = up.cross(left);  // up_vote passes left = front x up
  double lo = 1e300, hi = -1e300;
  for (const Vec3& s : pts) {
    const Vec3 p = s - nose;
    if (std::abs(p.dot(up) - h) > slab || p.dot(front) < -behind) continue;
    lo = std::min(lo, p.dot(left));
    hi = std::max(hi, p.dot(left));
  }
  return hi > lo ? hi - lo : 0;
}

// > 0 when `up` is the head's up, < 0 when it is upside down: the cranium
// is wider than the jaw and the neck below it. The usual +Y / +Z up
// conventions only break near-ties.
double up_vote(const std::vector<Vec3>& pts, const Vec3& tip, const Vec3& up, const Vec3& left, double rms) {
  // Both the whole head and its front half (forehead and temples above,
  // the chin below): a face leaning back makes the first unreliable, a wide
  // jaw the second; together they held on every head we have.
  double shape = 0;
  for (double behind : {1e300, 0.6 * rms})
    shape += (width_at(pts, tip, up, left, 0.5 * rms, 0.05 * rms, behind) -
              width_at(pts, tip, up, left, -0.5 * rms, 0.05 * rms, behind)) / rms;
  const double prior = std::max(up.y(), up.z()) > 0.8 ? 1 : (std::min(up.y(), up.z()) < -0.8 ? -1 : 0);
  return shape + 0.02 * prior;
}

// Of the peak and its rivals (the other features' peaks seen within
// kRivalTurn of its direction), the one highest along up (the frame's, as
// seen from the peak): where lips or a chin stand out as much as the nose,
// or more, the nose is the one above. ICT 8210's lower lip stood out more
// than its nose (0.099 against 0.095 of rms), 10139's seen from 30 degrees
// below (0.125 against 0.090), and took the tip.
const Peak& highest_rival(const std::vector<Peak>& peaks, const Peak& peak, const Vec3& up, double rms) {
  const Peak* highest = &peak;
  for (const Peak& p : peaks)
    if (other_features(p.p, peak.p, rms) && p.d.dot(peak.d) >= std::cos(kRivalTurn) &&
        up.dot(p.p.tip) > up.dot(highest->p.tip))
      highest = &p;
  return *highest;
}

// Area-weighted mean normal of the skin triangles within radius of c: the
// way the face as a whole looks (forehead, cheeks and chin balance), which
// is steadier than the nose's own axis. Triangles count with the winding of
// their neighbours (Topology::winding), so flipped faces do not cancel it.
Vec3 mean_normal(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin, const Vec3& c, double radius) {
  Vec3 sum = Vec3::Zero();
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (!skin[mesh.triangles(t, 0)] || !topo.winding[t]) continue;
    const Vec3 a = mesh.vertices.row(mesh.triangles(t, 0)), b = mesh.vertices.row(mesh.triangles(t, 1)),
               d = mesh.vertices.row(mesh.triangles(t, 2));
    if (((a + b + d) / 3 - c).norm() < radius) sum += double(topo.winding[t]) * (b - a).cross(d - a);
  }
  return sum;
}

void measure(HeadFrame& f, const Mesh& mesh, const std::vector<int>& pts) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (int v : pts) {
    const Vec3 l = f.local(row(mesh, v));
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(l);
  }
  f.height = hi.y() - lo.y();
  f.depth = hi.z() - lo.z();
  // The width at the nose's height, so shoulders or a bust do not count.
  const double slab = 0.1 * (hi.x() - lo.x());
  double left = -1e300, right = 1e300;
  for (int v : pts) {
    const Vec3 l = f.local(row(mesh, v));
    if (std::abs(l.y()) > slab) continue;
    left = std::max(left, l.x());
    right = std::min(right, l.x());
  }
  f.width = left - right;
}

// The most forward skin vertex within `radius` of `near` (all skin when radius <= 0).
// `near` is a surface sample, not a vertex: on triangles larger than the
// radius no vertex may lie within it, so the radius reaches at least as far
// as the nearest vertex (found by fuzz_detect; it returned -1 and the
// caller read vertex -1).
int most_forward(const Mesh& mesh, const std::vector<int>& pts, const Vec3& front, const Vec3& near, double radius) {
  if (radius > 0) {
    double nearest = 1e300;
    for (int v : pts) nearest = std::min(nearest, (row(mesh, v) - near).norm());
    radius = std::max(radius, nearest);
  }
  int best = -1;
  double top = -1e300;
  for (int v : pts) {
    const Vec3 p = row(mesh, v);
    if (radius > 0 && (p - near).norm() > radius) continue;
    if (front.dot(p) > top) { top = front.dot(p); best = v; }
  }
  return best;
}

}  // namespace

std::vector<char> part_mask(const Topology& topo, int part) {
  std::vector<char> mask(static_cast<size_t>(topo.vertex_count()));
  for (int v = 0; v < topo.vertex_count(); ++v) mask[v] = topo.part[v] == part;
  return mask;
}

std::vector<char> largest_part_mask(const Mesh& mesh, const Topology& topo) {
  const std::vector<double> area = part_areas(mesh, topo);
  return part_mask(topo, static_cast<int>(std::max_element(area.begin(), area.end()) - area.begin()));
}

Skin detect_skin_and_frame(const Mesh& mesh, const Topology& topo, const FrameOptions& options) {
  const std::vector<double> area = part_areas(mesh, topo);
  std::vector<int> parts(area.size());
  std::iota(parts.begin(), parts.end(), 0);
  std::stable_sort(parts.begin(), parts.end(), [&](int a, int b) { return area[a] > area[b]; });
  std::optional<InputError> first;
  for (size_t k = 0; k < parts.size() && k < 5; ++k) {
    if (k > 0 && !(area[parts[k]] >= area[parts[0]] / 20)) break;
    std::vector<char> mask = part_mask(topo, parts[k]);
    try {
      HeadFrame frame = detect_frame(mesh, topo, mask, options);
      return {std::move(mask), std::move(frame)};
    } catch (const InputError& e) {
      if (!first) first = e;
    }
  }
  throw *first;
}

std::vector<char> skin_of_frame(const Mesh& mesh, const Topology& topo, const HeadFrame& frame) {
  Eigen::Index nearest = 0;
  (mesh.vertices.rowwise() - frame.nose.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  return part_mask(topo, topo.part[static_cast<size_t>(nearest)]);
}

HeadFrame detect_frame(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                       const FrameOptions& options) {
  const std::vector<int> all = representatives(topo, skin);
  if (all.size() < 50)
    throw InputError("the mesh is too small to be a head (" + std::to_string(all.size()) +
                     " vertices on its largest part)");
  // Even samples: the mirror plane must not lean towards the denser half,
  // nor the nose search miss a coarse mask's nose.
  const std::vector<Vec3> pts = sample_surface(mesh, skin, 12000, &topo.winding);
  const MirrorPlane plane = find_mirror_plane(pts);
  double rms = 0;
  for (const Vec3& p : pts) rms += (p - plane.point).squaredNorm();
  rms = std::sqrt(rms / double(pts.size()));

  HeadFrame f;
  f.symmetry_error = plane.error;
  // Where the nose was seen; the tip is looked for near it only, so a chin
  // or lip that is nearly as far forward never wins.
  Vec3 near_nose = plane.point;
  double nose_reach = 0;
  // Up: the mirror plane's direction across the front, the way up_vote says.
  auto detect_up = [&] {
    Vec3 up = plane.normal.cross(f.front).normalized();
    const Vec3 tip = row(mesh, most_forward(mesh, all, f.front, near_nose, nose_reach));
    if (up_vote(pts, tip, up, f.front.cross(up), rms) < 0) up = -up;
    f.up = up;
    f.up_from = "detected";
  };
  if (options.up_hint) {
    f.up = options.up_hint->normalized();
    f.up_from = "hint";
  }
  if (options.front_hint) {
    f.front = options.front_hint->normalized();
    f.front_from = "hint";
  } else {
    // Directions in the mirror plane (or perpendicular to the given up).
    const Vec3 axis = options.up_hint ? f.up : plane.normal;
    const Vec3 a = axis.unitOrthogonal(), b = axis.cross(a);
    const SpatialGrid near_tip(pts, 0.35 * rms);
    std::vector<Vec3> midline;
    for (const Vec3& p : pts)
      if (std::abs((p - plane.point).dot(plane.normal)) <= 0.1 * rms) midline.push_back(p);
    // The best at 10 degrees, refined; or another feature (its tip apart)
    // that refined stands out more: ICT 7514's lips stand as far forward as
    // its nose, and seen 20 degrees below the nose's own direction they
    // out-scored the nose seen 10 degrees off its (0.114 against 0.100;
    // refined, the nose scores 0.117). The front came out 22 degrees down
    // and the nose tip on the lips. (Twin peaks on one nose keep the first:
    // taking the better one turned some fronts by 1-2 degrees.)
    // The open edge's vertices, and its edges' median length (the whole
    // skin's median took a third of the frame's time on a 2M-vertex scan).
    std::vector<Vec3> open_edge;
    std::vector<double> steps;
    for (int v : all) {
      if (!topo.boundary[v]) continue;
      open_edge.push_back(row(mesh, v));
      topo.for_each_neighbour(v, [&](int j) {
        if (topo.boundary[j] && j > v) steps.push_back((row(mesh, v) - row(mesh, j)).norm());
      });
    }
    const double rim_reach = std::clamp(steps.empty() ? 0.0 : median(steps), kRimReach * rms, kMostRimReach * rms);
    const SpatialGrid rim(open_edge, rim_reach);
    const std::vector<Peak> peaks = protrusion_peaks({midline, near_tip, rim, rim_reach}, a, b, rms);
    const Peak* chosen = peaks.empty() ? nullptr : &peaks.front();
    for (const Peak& p : peaks)
      if (p.p.score > chosen->p.score && other_features(p.p, peaks.front().p, rms)) chosen = &p;
    // A real nose stands out by 0.1-0.2 of the head's radius; a ball or a
    // smooth blob by a few hundredths at most.
    if (!chosen || chosen->p.score / rms < kMinNoseProminence)
      throw InputError("no nose found: the mesh does not look like a face");
    // The front seen from a peak: its direction, then the mean normal of
    // the face round its tip; and up.
    auto aim_at = [&](const Peak& peak) {
      f.front = peak.d;
      near_nose = peak.p.tip;
      nose_reach = 0.15 * rms;
      Vec3 look = mean_normal(mesh, topo, skin, peak.p.tip, 0.5 * rms);
      look -= look.dot(axis) * axis;
      // A mesh wound inside out (normals inwards) shows the same face: its
      // mean normal is taken along the way the nose points.
      if (look.dot(f.front) < 0) look = -look;
      if (look.norm() > 0 && look.normalized().dot(f.front) > 0.5) f.front = look.normalized();
      if (!options.up_hint) detect_up();
    };
    aim_at(*chosen);
    const Peak& nose = highest_rival(peaks, *chosen, f.up, rms);
    if (&nose != chosen) aim_at(nose);
    f.nose_prominence = nose.p.score / rms;
    f.front_from = "detected";
  }
  if (!options.up_hint && options.front_hint) detect_up();
  // Orthonormalise, keeping up (given, or the better-determined axis).
  f.front = (f.front - f.front.dot(f.up) * f.up).normalized();
  f.left = f.up.cross(f.front);
  f.nose_vertex = most_forward(mesh, all, f.front, near_nose, nose_reach);
  f.nose = row(mesh, f.nose_vertex);
  measure(f, mesh, all);
  return f;
}

HeadFrame pitch_frame(const HeadFrame& frame, double pitch, const Mesh& mesh, const std::vector<char>& skin) {
  HeadFrame f = frame;
  const Eigen::AngleAxisd turn(-pitch, frame.left);
  f.up = turn * frame.up;
  f.front = turn * frame.front;
  std::vector<int> pts;
  pts.reserve(static_cast<size_t>(std::count_if(skin.begin(), skin.end(), [](char c) { return c != 0; })));
  for (int v = 0; v < static_cast<int>(skin.size()); ++v)
    if (skin[v]) pts.push_back(v);
  // Turning a rounded tip by up to 30 degrees moves its most forward point
  // by half its radius of curvature (a few mm); any further and a full
  // upper lip, a few cm below, could take its place.
  f.nose_vertex = most_forward(mesh, pts, f.front, frame.nose, 0.06 * frame.width);
  f.nose = row(mesh, f.nose_vertex);
  measure(f, mesh, pts);
  return f;
}

}  // namespace facerig
