#include "facerig/eyelids.hpp"

#include <algorithm>
#include <cmath>
#include <climits>
#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "facerig/median.hpp"
#include "facerig/radial_rays.hpp"
#include "facerig/radix_sort.hpp"
#include "facerig/spatial_grid.hpp"
#include "facerig/sphere_fit.hpp"
#include "facerig/even_out.hpp"
#include "facerig/untangle.hpp"

namespace facerig {
namespace {

constexpr const char* kFitted = "eyeball part";
// eyelid_gap leaves out this share of the opening at each corner (where
// the rims already meet, round the caruncle and the outer canthus).
constexpr double kGapTrim = 0.05;
// find_rims tries up to this many vertices in from each end of the opening
// as its corners, where the ends themselves split it badly.
constexpr int kEndTries = 8;
// Rim vertices meet the meeting line averaged over this share of the
// eyeball's radius either side along the axis. Where the rims' angles jump
// within a few vertices (round the caruncle) the line bends sharply, and
// each rim's polyline, between its own vertices, cut the bend its own way:
// ICT 7500, 7503, 7607 and 7618 kept gaps of 1.03-1.35 % IOD there, and on
// 7700-7723, which were not looked at while choosing it, blink failures
// went from 4 eyes to 1. A third less or more folded or opened other eyes
// (7414, 7306 and 7206; 7208).
constexpr double kMeetSmoothing = 0.015;
// The turns ease in over this share of the opening at each corner, within
// the share eyelid_gap leaves out: where the rims' polylines cross into the
// eased part, the vertex beyond is then closed too (eased over all of
// kGapTrim, ICT 7104's right eye kept a gap of 1.0 % IOD where the corner
// begins).
constexpr double kEaseIn = 0.7 * kGapTrim;
// Lid skin facing away from the eye counts as its outer surface down to
// this share of the eyeball's radius inside the sphere (find_rims).
constexpr double kPressed = 0.01;
// untangle_closed first moves a rim vertex no farther than this share of
// the eyeball's radius from where it met the other rim: a triangle with all
// its corners on the rim (where it zigzags) lies flat on the meeting line
// and needs a little room to face the right way; more opens the eye (a
// closed eye is open by at most 1 % of the inter-ocular distance, about 6 %
// of R). Beyond the span eyelid_gap measures (the corners) kCornerGive.
constexpr double kRimGive = 0.005;
constexpr double kCornerGive = 0.03;
// Each doubled this many times at most, where triangles are still turned over.
constexpr int kGiveSteps = 4;
// untangle_closed may leave the closed eye open this many times the gap a
// blink closes to (most_gap), or than it was before it, while the rims
// give; meet_rims closes it again after. Held to most_gap itself, the mend
// stopped short at the inner corners of ICT 7206, 7301 and 7822, which kept
// 3-6 triangles turned over (1.25 mended 7301 only; 1.5-3 all three,
// alike). Allowed only what it was (not 1.5 times that), ICT 7006
// decimated to a seventh, open 3.5 % IOD at a corner before it, kept 2.
constexpr double kMendOpens = 1.5;
// meet_rims, mending what moving a rim vertex turns over, lets the other
// rim vertices give this share of the eyeball's radius (0.015: 2 failing
// checks left on 12 heads decimated to a third; 0.03 and 0.06: none).
constexpr double kMeetGive = 0.03;
// meet_rims mends what moving a rim vertex turns over at most kMeetMends
// times a lid, and no more once kMeetStuck of those mends left triangles
// turned over, and tries at most kMeetTries times a rim vertex. Each mend
// sweeps the lid's skin up to mend_rounds times; on a fuzzed mesh of 204
// vertices none ever came untangled, and its lids took 4 s (15 under ASan)
// with no limit, 0.04 s (10 under ASan, libFuzzer's limit) with only the
// first and last, 0.009 s (1.4 under ASan) with all three. Of
// the mends on 48 clean ICT heads, 24 decimated ones and 72 noisy ones
// (1-10 a lid), 2 left triangles turned over, each the only one in its lid.
constexpr int kMeetMends = 40;
constexpr int kMeetStuck = 2;
constexpr size_t kMeetTries = 4;
// The mend may take lid skin to this share of the radius off the eyeball,
// inside the clearance the blink keeps (EyelidOptions::lid_clearance): ICT
// 7008's outer corner lies pressed onto the eyeball, and 3 triangles there
// could not turn back without going nearer.
constexpr double kMendClearance = 0.002;
// cover_eyeball pushes the closed lid out over the eyeball this many rounds
// at most (each round's push makes other triangles the outermost).
constexpr int kCoverRounds = 4;
// It leaves the lid passing up to this share of the eyeball's radius short
// of where it must (a tenth of lid_clearance). Looking at every eyeball
// vertex in front, not only those seen at rest, clean ICT heads fell short
// by at most 0.0011 R, and pushing that out took all 4 rounds a lid.
constexpr double kCoverSlack = 0.002;
// A triangle crossed nearest its corners off the lid (which never move)
// pushes its lid corners out by at most 1 / kCoverLeast times the shortfall.
constexpr double kCoverLeast = 0.25;
// A round of pushes that turns triangles over, or opens the eye past the
// gap a blink closes to (or what it was), is halved, down to this share.
constexpr double kCoverLeastShare = 0.125;
// match_rims_outwards evens the rims' distances out this many rounds at most.
constexpr int kMatchRounds = 8;
// round_jutting_skin looks only where the opening is at least this share of its widest.
constexpr double kJutWidth = 0.25;
constexpr double kRimAngle = 1.2;  // radians from straight ahead: rims lie nearer (the zone ends at pi/2)

// A vertex in the eye's chart: along the axis, the angle about it (0 straight
// ahead, positive up) and the distance from the centre.
struct Chart {
  double s, theta, r;
  double rho;  // distance from the axis: what a turn keeps and a stretch changes
};

Chart chart(const Vec3& p, const Eyelid& lid, const HeadFrame& f) {
  const Vec3 d = p - lid.centre;
  const double s = d.dot(lid.axis);
  return {s, std::atan2(d.dot(f.up), d.dot(f.front)), d.norm(), (d - s * lid.axis).norm()};
}

// A gap between the rims, at a rim vertex `vertex` at s along the axis.
struct RimGap {
  double gap, s;
  int vertex;
  bool upper;     // on the upper rim
  bool measured;  // where eyelid_gap measures
};

// 1 at t <= 0, 0 at t >= 1, a raised cosine between (no kink where it ends).
double fade(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return 0.5 * (1 + std::cos(M_PI * t));
}

// A rim's vertices with their places along the axis at x, in that order.
std::vector<std::pair<double, int>> along_axis(const Points& x, const std::vector<int>& rim, const Eyelid& lid) {
  std::vector<std::pair<double, int>> out;
  for (int v : rim) out.emplace_back((x.row(v).transpose() - lid.centre).dot(lid.axis), v);
  std::sort(out.begin(), out.end());
  return out;
}

// Where along the axis both rims run (from the later start to the earlier
// end of the two, over their vertices at x): the span a blink closes and
// eyelid_gap measures. The rims' ends keep their place along the axis (only
// vertices between them slide), so the span is the same at rest and closed.
std::pair<double, double> rims_span(const Points& x, const Eyelid& lid) {
  auto range = [&](const std::vector<int>& rim) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int v : rim) {
      const double s = (x.row(v).transpose() - lid.centre).dot(lid.axis);
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
    return std::pair{lo, hi};
  };
  const auto [ulo, uhi] = range(lid.upper_rim);
  const auto [llo, lhi] = range(lid.lower_rim);
  return {std::max(ulo, llo), std::min(uhi, lhi)};
}

// Whether s lies where eyelid_gap measures: in the rims' common span
// (rims_span) less kGapTrim of it at each end.
bool measured(double s, const std::pair<double, double>& span) {
  const double trim = kGapTrim * (span.second - span.first);
  return s > span.first + trim && s < span.second - trim;
}

// Rim vertices outside where eyelid_gap measures whose neighbour along the
// rim lies inside: the rim's polyline between the two is measured in part.
std::unordered_set<int> bridging_rim_vertices(const Points& x, const Eyelid& lid, const std::pair<double, double>& span) {
  std::unordered_set<int> out;
  for (const std::vector<int>* rim : {&lid.upper_rim, &lid.lower_rim}) {
    const auto ordered = along_axis(x, *rim, lid);
    for (size_t i = 0; i + 1 < ordered.size(); ++i) {
      const bool in_a = measured(ordered[i].first, span), in_b = measured(ordered[i + 1].first, span);
      if (in_a != in_b) out.insert(in_a ? ordered[i + 1].second : ordered[i].second);
    }
  }
  return out;
}

// Per-part vertex lists.
std::vector<std::vector<int>> vertices_by_part(const Topology& topo) {
  std::vector<std::vector<int>> out(static_cast<size_t>(topo.part_count));
  for (int v = 0; v < topo.vertex_count(); ++v) out[topo.part[v]].push_back(v);
  return out;
}

Points rows(const Points& all, const std::vector<int>& idx) {
  Points p(static_cast<Eigen::Index>(idx.size()), 3);
  for (size_t i = 0; i < idx.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = all.row(idx[i]);
  return p;
}

// Whether a part lies in the eyeball as its sclera and iris do: a third or
// more of its vertices inside the sphere, half within kInEyeball of its
// radius.
// Why: on half the ICT identities the sclera or the iris bulges past the
// fitted eye patch's sphere by more than a tenth (to 1.11-1.19 of its
// radius: the cornea; their own centres lie 0.2-0.3 radii off the patch's),
// so they were taken for parts lying on the skin and followed it: a blink
// dragged the eyeball's front along by up to 16 % IOD, and it showed
// through the closed lids (ICT 7200: 80 of its vertices). Lash cards and
// shells along the lid margins lie outside. At 1.05 ICT's outer eye shell
// (a whole sphere, 770 vertices, set forwards of the patch's: median 1.03-
// 1.06 radii) was left out on 3 of 300 identities (9000_12, 9300_1 and
// 9300_62's right eyes) and moved with the blink, by 6.9 % IOD; over those
// heads and the shared ones no part that is no eyeball's has a third of
// its vertices inside and half within 1.15.
constexpr double kInEyeball = 1.1;
bool lies_in_eyeball(const Mesh& mesh, const std::vector<int>& part, const Eyelid& lid) {
  std::vector<double> r;
  for (int v : part) r.push_back((mesh.vertices.row(v).transpose() - lid.centre).norm() / lid.radius);
  const auto inside = std::count_if(r.begin(), r.end(), [](double x) { return x < 1.0; });
  return !r.empty() && 3 * inside >= static_cast<long>(r.size()) && median(r) <= kInEyeball;
}

// The eyeball: the largest sphere-like part (radius 0.3-0.9 of the corner
// distance) centred near where the corners put the eye; with it every part
// inside that sphere (iris, cornea, lens) or lying mostly in it
// (lies_in_eyeball). Sphere-like is either modelled on
// a sphere (RMS misfit under 2 % of the radius: ICT's 24-vertex eye patch,
// whose sphere the lids were tuned to) or round at least a hemisphere
// (concentration <= 0.6) within 15 %: a scan's noise (ICT's eyeballs
// jittered by 0.1 % of the head's size misfit by 6 %) then still finds the
// eyeball, where lash cards, which fit some sphere to 3-8 % there, do not
// pass. Without one the centre sits a third of the corner distance behind
// the corners' midpoint and a little above it, radius 0.55 of the distance
// (an adult's 12 mm eyeball in a 22 mm wide eye opening; ICT's eyes agree).
void place_eyeball(Eyelid& lid, const Mesh& mesh, const std::vector<std::vector<int>>& parts,
                   const std::vector<char>& skin, const Vec3& inner, const Vec3& outer, const HeadFrame& f) {
  const double span = (outer - inner).norm();
  const Vec3 guess = 0.5 * (inner + outer) + 0.1 * span * f.up - 0.33 * span * f.front;
  lid.centre = guess;
  lid.radius = 0.55 * span;
  lid.centre_from = "estimated from the eye corners";
  double best = 0, misfit = 0;
  size_t fitted = 0;
  for (size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].size() < 20 || skin[parts[k].front()]) continue;
    const Sphere s = fit_sphere(rows(mesh.vertices, parts[k]));
    const bool modelled = s.rms_error <= 0.02 * s.radius;
    const bool round = s.rms_error <= 0.15 * s.radius && s.concentration <= 0.6;
    if (s.radius < 0.3 * span || s.radius > 0.9 * span || !(modelled || round)) continue;
    if ((s.centre - guess).norm() > 0.5 * span || s.radius <= best) continue;
    best = s.radius;
    misfit = s.rms_error;
    fitted = k;
    lid.centre = s.centre;
    lid.radius = s.radius;
    lid.centre_from = kFitted;
  }
  if (best == 0) return;  // a guessed sphere says nothing about which parts are the eye
  // Inside: within a tenth of the radius beyond it, or three misfits where
  // noise scatters the parts' vertices further (the fitted part is the eye
  // whatever its noise).
  const double reach = std::max(1.1 * lid.radius, lid.radius + 3 * misfit);
  for (size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].empty() || skin[parts[k].front()]) continue;
    bool inside = true;
    for (int v : parts[k]) inside &= (mesh.vertices.row(v).transpose() - lid.centre).norm() <= reach;
    if (inside || k == fitted || lies_in_eyeball(mesh, parts[k], lid)) lid.eyeball_parts.push_back(static_cast<int>(k));
  }
}

struct RimNode {
  double s, theta, rho;
  int vertex;  // -1 for the closing nodes at the opening's ends
};

// The rim's angle and distance from the axis at s, interpolated between
// its nodes (clamped to the ends).
std::pair<double, double> rim_at(const std::vector<RimNode>& rim, double s) {
  auto hi = std::lower_bound(rim.begin(), rim.end(), s, [](const RimNode& n, double x) { return n.s < x; });
  if (hi == rim.begin()) return {hi->theta, hi->rho};
  if (hi == rim.end()) return {rim.back().theta, rim.back().rho};
  const auto lo = hi - 1;
  const double t = hi->s > lo->s ? (s - lo->s) / (hi->s - lo->s) : 0.0;
  return {lo->theta + t * (hi->theta - lo->theta), lo->rho + t * (hi->rho - lo->rho)};
}

// The rim as a function of s: where it runs almost straight up or down (at
// the corners, round the caruncle) several of its vertices share one s, and
// only the one nearest the opening bounds it there (the others lie on the
// lid beyond it). Drops every node with a nearer one closer along s than
// half the rim's usual spacing.
std::vector<RimNode> envelope(const std::vector<RimNode>& rim, bool upper) {
  std::vector<double> step;
  for (size_t i = 1; i < rim.size(); ++i) step.push_back(rim[i].s - rim[i - 1].s);
  if (step.empty()) return rim;
  const double near = 0.5 * median(step);
  std::vector<RimNode> out;
  for (const RimNode& a : rim) {
    bool beaten = false;
    for (const RimNode& b : rim)
      beaten |= &a != &b && std::abs(a.s - b.s) < near && (upper ? b.theta < a.theta : b.theta > a.theta);
    if (!beaten) out.push_back(a);
  }
  return out;
}

// Fewest-edges path from `from` to `to` avoiding `blocked`, ends included;
// empty when there is none.
std::vector<int> shortest_path(const std::unordered_map<int, std::vector<int>>& next, int from, int to,
                               const std::unordered_set<int>& blocked) {
  std::unordered_map<int, int> came{{from, from}};
  std::deque<int> queue{from};
  while (!queue.empty() && !came.count(to)) {
    const int v = queue.front();
    queue.pop_front();
    const auto it = next.find(v);
    if (it == next.end()) continue;
    for (int u : it->second)
      if (!came.count(u) && !blocked.count(u)) {
        came[u] = v;
        queue.push_back(u);
      }
  }
  if (!came.count(to)) return {};
  std::vector<int> path{to};
  while (path.back() != from) path.push_back(came[path.back()]);
  std::reverse(path.begin(), path.end());
  return path;
}

// Where the rims meet at s, in angle: `share` of the way up from the lower
// rim to the upper, averaged over s +- half (5 samples kept within lo..hi);
// nothing where the rims are closed over the whole window.
std::optional<double> meeting_angle(const std::vector<RimNode>& upper, const std::vector<RimNode>& lower, double s,
                                    double share, double half, double lo, double hi) {
  double sum = 0;
  int count = 0;
  for (int k = -2; k <= 2; ++k) {
    const double at = std::clamp(s + 0.5 * k * half, lo, hi);
    const double tu = rim_at(upper, at).first, tl = rim_at(lower, at).first;
    if (tu <= tl) continue;
    sum += tl + share * (tu - tl);
    ++count;
  }
  if (!count) return std::nullopt;
  return sum / count;
}

bool rim_nodes(std::vector<RimNode>& upper, std::vector<RimNode>& lower, Eyelid& lid);

// The opening's widest stretch of angle at s: the polygon round it (its
// rims' ways, in the eye's chart) crosses the line at s an even number of
// times, and every other gap between crossings lies inside. Half-open
// crossings count a vertex the line only touches twice or not at all.
std::pair<double, double> widest_opening_at(const std::vector<std::pair<double, double>>& polygon, double s) {
  std::vector<double> cross;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const auto& [sa, ta] = polygon[i];
    const auto& [sb, tb] = polygon[(i + 1) % polygon.size()];
    if ((sa <= s) != (sb <= s)) cross.push_back(ta + (s - sa) / (sb - sa) * (tb - ta));
  }
  std::sort(cross.begin(), cross.end());
  std::pair<double, double> widest{0, 0};
  for (size_t i = 0; i + 1 < cross.size(); i += 2)
    if (cross[i + 1] - cross[i] > widest.second - widest.first) widest = {cross[i], cross[i + 1]};
  return widest;
}

// The vertices where a way runs out and back round skin that juts into the
// opening: the lower way's edges at or above the top of the opening's
// widest stretch at their s, the upper way's at or below its bottom, and
// the vertices between two such along the way where it runs up or down (the
// jutting skin's tip). Those bound no rim: they are lid skin.
// ICT 7721's right caruncle lies along the upper rim, a sliver of a slit
// above it, and the lower way runs round it: taken for the lower rim, the
// caruncle left the eye open 5.3 % IOD. Only edges that run along the axis
// (at least half the ways' median step), and only where the stretch is at
// least kJutWidth of the opening's widest: where the ways run up and down
// (the corners) the polygon zigzags across itself.
std::unordered_set<int> round_jutting_skin(const std::vector<int>& upper_way, const std::vector<int>& lower_way,
                                           const std::vector<Chart>& at) {
  std::vector<int> loop(upper_way);
  loop.insert(loop.end(), lower_way.rbegin() + 1, lower_way.rend() - 1);
  std::vector<std::pair<double, double>> polygon;
  for (int v : loop) polygon.emplace_back(at[v].s, at[v].theta);
  std::vector<double> steps;
  for (size_t i = 0; i < loop.size(); ++i) steps.push_back(std::abs(polygon[(i + 1) % loop.size()].first - polygon[i].first));
  const double least_step = 0.5 * median(steps);
  struct Edge {
    size_t i;
    double theta, bottom, top;
  };
  std::vector<Edge> along;
  double most = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const auto& [sa, ta] = polygon[i];
    const auto& [sb, tb] = polygon[(i + 1) % loop.size()];
    if (std::abs(sb - sa) < least_step) continue;
    const auto [bottom, top] = widest_opening_at(polygon, 0.5 * (sa + sb));
    along.push_back({i, 0.5 * (ta + tb), bottom, top});
    most = std::max(most, top - bottom);
  }
  std::unordered_set<int> out, judged;
  const double slack = 1e-9 * (1 + most);
  for (const Edge& e : along) {
    if (e.top - e.bottom < kJutWidth * most) continue;
    const int a = loop[e.i], b = loop[(e.i + 1) % loop.size()];
    judged.insert({a, b});
    if (e.i + 1 < upper_way.size() ? e.theta <= e.bottom + slack : e.theta >= e.top - slack) out.insert({a, b});
  }
  for (const std::vector<int>* way : {&upper_way, &lower_way}) {
    size_t last = way->size();  // the latest judged vertex, along the way
    for (size_t i = 0; i < way->size(); ++i) {
      const int v = (*way)[i];
      if (!judged.count(v)) continue;
      if (last < i && out.count(v) && out.count((*way)[last]))
        for (size_t k = last + 1; k < i; ++k) out.insert((*way)[k]);
      last = i;
    }
  }
  return out;
}

// The opening: where the lids' outer surface has no triangles. Its rims are
// the boundary edges of the outer lid triangles (those whose corners all lie
// on the lid surface, outside the eyeball, near the eye); the largest
// connected set of them, split by the line between its ends into the upper
// and the lower rim. A hole in the skin (an eye
// modelled without a socket) is such an opening too; lids modelled closed
// have none. The triangles are looked at with their corners at `x` (the
// mesh's vertices, or a noisy surface's smoothed: build_eyelids), the rims'
// nodes are charted where the mesh has them.
bool find_rims(const Mesh& mesh, const Points& x, const Topology& topo, const std::vector<char>& lid_skin,
               const HeadFrame& f, const Chart& inner, const Chart& outer, bool fitted, const EyelidOptions& o,
               std::vector<RimNode>& upper, std::vector<RimNode>& lower, Eyelid& lid) {
  const double span = std::abs(outer.s - inner.s);
  const double lo = std::min(inner.s, outer.s) - o.corner_margin * span;
  const double hi = std::max(inner.s, outer.s) + o.corner_margin * span;
  const int n = topo.vertex_count();
  std::vector<Chart> at(static_cast<size_t>(n));
  std::vector<char> outside(static_cast<size_t>(n), 0);
  // Without an eyeball part the sphere is a guess: only holes are openings.
  const double clear = fitted ? (1 + o.lid_clearance) * lid.radius : 0.0;
  for (int v = 0; v < n; ++v) {
    if (!lid_skin[v] || topo.representative[v] != v) continue;
    const Vec3 p = x.row(v).transpose();
    const double r = (p - lid.centre).norm();
    at[v] = r < 2 * o.outer_reach * lid.radius ? chart(p, lid, f) : Chart{0, 0, r, r};  // (far: only r is looked at)
    outside[v] = r > clear;  // no other limit here: a limit would cut edges that look like rims
  }
  // The outer triangles near the eye (far from it no edge can be a rim:
  // those lie within inner_reach, and leaving such triangles out cuts no rim
  // candidate's neighbour), each with the way it faces: +1 away from the
  // eye's centre, -1 towards it. The lid's outer surface is wound the way
  // most of those well beyond the rims face.
  struct Outer {
    Eigen::Vector3i c;
    int facing;
    double farthest;
    bool clear;  // every corner outside the eyeball's clearance
    double nearest;
  };
  std::vector<Outer> near;
  int away = 0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3i c = welded_triangle(mesh, topo, t);
    if (!lid_skin[c[0]] || !lid_skin[c[1]] || !lid_skin[c[2]] || c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
    const double nearest = std::min({at[c[0]].r, at[c[1]].r, at[c[2]].r});
    if (nearest > o.outer_reach * lid.radius) continue;
    const Vec3 p = x.row(c[0]).transpose(), q = x.row(c[1]).transpose(), u = x.row(c[2]).transpose();
    const double f = double(topo.winding[t]) * (q - p).cross(u - p).dot((p + q + u) / 3 - lid.centre);
    near.push_back({c, f > 0 ? 1 : f < 0 ? -1 : 0, std::max({at[c[0]].r, at[c[1]].r, at[c[2]].r}),
                    outside[c[0]] && outside[c[1]] && outside[c[2]], nearest});
    if (nearest > o.inner_reach * lid.radius && near.back().clear) away += near.back().facing;
  }
  // Lid skin within the clearance that faces away from the eye is still the
  // lids' outer surface, unless it lies kPressed or more inside the sphere:
  // ICT's identities press the lower lid onto the eyeball towards the outer
  // corner (7008: about 60 triangles a side), and with those left out the
  // rim ran round them and the lid closed over a zigzag (full-blink folds
  // over ICT 7000-7011 948 -> 751, 7011's gap 1.34 -> 0.89 % IOD). Taken
  // from deeper in (5-10 % of the radius), the caruncle's skin joined the
  // rims and their steep runs there left gaps of 1-3 %.
  near.erase(std::remove_if(near.begin(), near.end(),
                            [&](const Outer& t) {
                              return !t.clear && (t.facing * away <= 0 || t.nearest < (1 - kPressed) * lid.radius);
                            }),
             near.end());
  // Edges of the outer triangles, and how many of those triangles share each.
  // Skin hugging the eyeball and facing it is the socket's lining behind the
  // lids, not their outer surface, even where it lies a little beyond the
  // clearance: with it the rim would run round behind the lid.
  std::vector<uint64_t> edges;
  for (const Outer& t : near) {
    if (fitted && t.farthest < o.lining_reach * lid.radius && t.facing * away < 0) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = std::min(t.c[k], t.c[(k + 1) % 3]), b = std::max(t.c[k], t.c[(k + 1) % 3]);
      edges.push_back(static_cast<uint64_t>(a) * n + b);
    }
  }
  radix_sort(edges, [](uint64_t e) { return e; });  // (std::sort was a third of the scan's lids)
  // Boundary edges near the corner line: the rim candidates, joined into sets.
  std::vector<int> group(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) group[v] = v;
  auto root = [&](int v) {
    while (group[v] != v) v = group[v] = group[group[v]];
    return v;
  };
  std::vector<char> on_rim(static_cast<size_t>(n), 0);
  std::vector<std::pair<int, int>> rim_edges;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) {
      const int a = static_cast<int>(edges[i] / n), b = static_cast<int>(edges[i] % n);
      const double s = 0.5 * (at[a].s + at[b].s);
      // (Edges the zone's own limits cut are not rims: those lie at the
      // reach, or straight above or below the centre.)
      if (s > lo && s < hi && std::max(at[a].r, at[b].r) < o.inner_reach * lid.radius &&
          std::max(std::abs(at[a].theta), std::abs(at[b].theta)) < kRimAngle) {
        on_rim[a] = on_rim[b] = 1;
        group[root(a)] = root(b);
        rim_edges.emplace_back(a, b);
      }
    }
    i = j;
  }
  std::vector<int> size(static_cast<size_t>(n), 0);
  int best = -1;
  for (int v = 0; v < n; ++v)
    if (on_rim[v] && ++size[root(v)] > (best < 0 ? 0 : size[best])) best = root(v);
  if (best < 0 || size[best] < 4) return false;
  // Round a loop the two ways from one end to the other are the rims, the
  // higher one the upper (an opening whose outer corner droops below the
  // inner one is no problem); what lies on neither way (a spur) goes by the
  // line between the ends.
  std::unordered_map<int, std::vector<int>> next;
  for (const auto& [a, b] : rim_edges)
    if (root(a) == best) next[a].push_back(b), next[b].push_back(a);
  // A loop cut open by the search's ends (a corner beyond it): close it.
  std::vector<int> ends;
  for (const auto& [v, around] : next)
    if (around.size() == 1) ends.push_back(v);
  if (ends.size() == 2) next[ends[0]].push_back(ends[1]), next[ends[1]].push_back(ends[0]);
  // Split at the opening's own corners (its ends along the axis), not the
  // landmarks': a corner landmark a little off would cut through a rim.
  std::vector<int> along;
  for (int v = 0; v < n; ++v)
    if (on_rim[v] && root(v) == best) along.push_back(v);
  std::sort(along.begin(), along.end(), [&](int a, int b) { return at[a].s < at[b].s || (at[a].s == at[b].s && a < b); });
  // The end farthest along may lie on a small loop hanging off the corner,
  // which only one way reaches (ICT 7408's right outer corner: the lower
  // rim's outer third was taken for the upper's, and that eye closed to
  // 4.7 % IOD). So pairs of vertices in from the ends are tried, nearest
  // first, for one that two separate ways join; failing that, the ends.
  int first = along.front(), last = along.back();
  std::vector<int> one, other;
  for (int tried = 0; tried <= 2 * kEndTries && other.empty(); ++tried)
    for (int i = std::max(0, tried - kEndTries); i <= std::min(tried, kEndTries) && other.empty(); ++i) {
      const size_t j = static_cast<size_t>(tried - i);
      if (static_cast<size_t>(i) + j + 2 > along.size()) continue;
      const int from = along[static_cast<size_t>(i)], to = along[along.size() - 1 - j];
      std::vector<int> way_one = shortest_path(next, from, to, {});
      std::vector<int> way_other =
          way_one.size() > 2 ? shortest_path(next, from, to, {way_one.begin() + 1, way_one.end() - 1}) : std::vector<int>{};
      if (tried == 0 || !way_other.empty()) {
        first = from, last = to;
        one = std::move(way_one), other = std::move(way_other);
      }
    }
  std::unordered_map<int, int> way;  // 1: on the higher way, -1: on the lower
  if (!other.empty()) {
    auto mean_theta = [&](const std::vector<int>& p) {
      double sum = 0;
      for (int v : p) sum += at[v].theta;
      return sum / static_cast<double>(p.size());
    };
    const bool one_up = mean_theta(one) > mean_theta(other);
    for (int v : one) way[v] = one_up ? 1 : -1;
    for (int v : other) way[v] = one_up ? -1 : 1;
  }
  std::unordered_set<int> jutting;
  if (!other.empty()) jutting = way[one[1]] > 0 ? round_jutting_skin(one, other, at) : round_jutting_skin(other, one, at);
  const Chart a = at[first], b = at[last];
  for (int v = 0; v < n; ++v) {
    if (!on_rim[v] || root(v) != best || v == first || v == last) continue;
    if (jutting.count(v)) continue;
    const auto w = way.find(v);
    const double line = a.theta + (at[v].s - a.s) / std::max(b.s - a.s, 1e-300) * (b.theta - a.theta);
    const bool up = w != way.end() ? w->second > 0 : at[v].theta > line;
    const Chart c = chart(mesh.vertices.row(v).transpose(), lid, f);
    (up ? upper : lower).push_back({c.s, c.theta, c.rho, v});
  }
  return rim_nodes(upper, lower, lid);
}

// The rims as functions of s: sorted, the lid's rim lists filled, each
// rim's envelope, and closing nodes where the rims meet at the ends.
bool rim_nodes(std::vector<RimNode>& upper, std::vector<RimNode>& lower, Eyelid& lid) {
  if (upper.size() < 2 || lower.size() < 2) return false;
  auto by_s = [](const RimNode& a, const RimNode& b) { return a.s < b.s; };
  std::sort(upper.begin(), upper.end(), by_s);
  std::sort(lower.begin(), lower.end(), by_s);
  for (const RimNode& n : upper) lid.upper_rim.push_back(n.vertex);
  for (const RimNode& n : lower) lid.lower_rim.push_back(n.vertex);
  upper = envelope(upper, true);
  lower = envelope(lower, false);
  // The rims meet at the opening's ends (its corners as the mesh has them).
  for (bool first : {true, false}) {
    const RimNode& u = first ? upper.front() : upper.back();
    const RimNode& l = first ? lower.front() : lower.back();
    const RimNode& end = (first ? u.s < l.s : u.s > l.s) ? u : l;
    const RimNode corner{end.s, end.theta, end.rho, -1};
    auto& other = &end == &u ? lower : upper;
    other.insert(first ? other.begin() : other.end(), corner);
  }
  return true;
}

// How near the centre lid skin may go: the eyeball's clearance round a
// fitted eyeball, the guessed sphere itself otherwise.
double lid_limit(const Eyelid& lid, const EyelidOptions& o) {
  return lid.centre_from == kFitted ? (1 + o.lid_clearance) * lid.radius : lid.radius;
}

// What a full blink does to one vertex.
struct Motion {
  double turn = 0, stretch = 0, slide = 0;
  Motion& operator+=(const Motion& o) { return turn += o.turn, stretch += o.stretch, slide += o.slide, *this; }
  Motion operator*(double k) const { return {turn * k, stretch * k, slide * k}; }
  Motion operator+(const Motion& o) const { return Motion(*this) += o; }
};

// A lid's motions by representative vertex (none off the lid), so
// neighbours can be averaged.
struct LidValues {
  std::vector<Motion> at;

  LidValues(const Eyelid& lid, const Topology& topo) : at(static_cast<size_t>(topo.vertex_count())) {
    for (size_t i = 0; i < lid.vertices.size(); ++i)
      at[topo.representative[lid.vertices[i]]] = {lid.turn[i], lid.stretch[i], lid.slide[i]};
  }
  // The mean over the one-ring of representative r.
  Motion around(const Topology& topo, int r) const {
    Motion sum;
    int n = 0;
    topo.for_each_neighbour(r, [&](int u) { sum += at[u], ++n; });
    return n ? sum * (1.0 / n) : at[r];
  }
  // Back into the lid (copies take their representative's values), each
  // stretch no less than `least(vertex)`.
  template <class Least> void store(Eyelid& lid, const Topology& topo, Least&& least) const {
    for (size_t i = 0; i < lid.vertices.size(); ++i) {
      const Motion& m = at[topo.representative[lid.vertices[i]]];
      lid.turn[i] = m.turn;
      lid.stretch[i] = std::max(m.stretch, least(lid.vertices[i]));
      lid.slide[i] = m.slide;
    }
  }
};

// A few rounds of averaging each lid vertex's motion with its
// neighbours' (0 beyond the lids), the rims held: the turn is worked out
// vertex by vertex from the chart, and where it changes fast between
// neighbours (the corners, the shells and lashes welded to the margins) the
// skin would fold over.
void smooth_turns(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::unordered_set<int>& rim, int rounds,
                  double lid_limit) {
  LidValues values(lid, topo);
  for (int k = 0; k < rounds; ++k) {
    LidValues next = values;
    for (int v : lid.vertices) {
      if (topo.representative[v] != v || rim.count(v)) continue;
      next.at[v] = (values.at[v] + values.around(topo, v)) * 0.5;
    }
    values = std::move(next);
  }
  // (and still never into the eyeball)
  values.store(lid, topo, [&](int v) {
    const Vec3 d = mesh.vertices.row(v).transpose() - lid.centre;
    const double s = d.dot(lid.axis), rho = (d - s * lid.axis).norm();
    const double rho_limit = std::sqrt(std::max(0.0, lid_limit * lid_limit - s * s));
    return rho > 0 ? std::min(0.0, rho_limit / rho - 1) : 0.0;
  });
}

// The triangles with a lid vertex: the only ones a blink can turn over.
std::vector<Eigen::Index> lid_triangles(const Eyelid& lid, const Mesh& mesh) {
  std::vector<char> on_lid(static_cast<size_t>(mesh.vertices.rows()), 0);
  for (int v : lid.vertices) on_lid[static_cast<size_t>(v)] = 1;
  std::vector<Eigen::Index> out;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    if (on_lid[mesh.triangles(t, 0)] || on_lid[mesh.triangles(t, 1)] || on_lid[mesh.triangles(t, 2)]) out.push_back(t);
  return out;
}

// Where a full blink still turns a triangle over, it is made to turn as
// one piece: its vertices take one turn, stretch and slide (a turn about
// the axis, a scaling away from it and a shift along it, which cannot turn
// a triangle over), that of its rim vertices where it has some, which keep
// meeting the other rim, and else the mean of its corners (0 off the lid). A triangle with all its
// corners on the rim (where the rim zigzags) is laid onto the meeting line
// otherwise, and turns over as often as not there. A vertex in several such
// triangles takes the mean of what they ask. Again, until none turns over or
// the rounds run out: each round stiffens one more ring round the crease
// (the eye's corners, the margins the eye shells are welded to).
// near: lid_triangles.
void unfold(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::unordered_set<int>& rim,
            const std::vector<Eigen::Index>& near, int rounds) {
  for (int round = 0; round < rounds; ++round) {
    Points x = mesh.vertices;
    blink(x, lid, 1.0);
    LidValues values(lid, topo);
    struct Ask {
      Motion sum;
      int count = 0;
    };
    std::unordered_map<int, Ask> asks;  // by representative
    for (Eigen::Index t : near) {
      if (!turned_over(mesh, x, t)) continue;
      int r[3], on_rim = 0;
      for (int k = 0; k < 3; ++k) on_rim += rim.count(r[k] = topo.representative[mesh.triangles(t, k)]) ? 1 : 0;
      const bool anchored = on_rim > 0;
      Motion shared;
      for (int k : r)
        if (!anchored || rim.count(k)) shared += values.at[k];
      shared = shared * (1.0 / (anchored ? on_rim : 3));
      for (int k : r)
        if (!anchored || !rim.count(k)) {
          Ask& a = asks[k];
          a.sum += shared;
          ++a.count;
        }
    }
    if (asks.empty()) return;
    for (const auto& [r, a] : asks) values.at[r] = a.sum * (1.0 / a.count);
    // (no nearer the eyeball than as modelled where stiffened)
    values.store(lid, topo, [&](int v) { return asks.count(topo.representative[v]) ? 0.0 : -1.0; });
  }
}

// d (from the centre) moved out from the axis, where needed, to lie at
// least `least` from the centre.
Vec3 kept_out(const Eyelid& lid, const Vec3& d, double least) {
  if (d.norm() >= least) return d;
  const double s = d.dot(lid.axis);
  const Vec3 q = d - s * lid.axis;
  if (!(q.norm() > 0)) return d;
  return s * lid.axis + q * (std::sqrt(std::max(0.0, least * least - s * s)) / q.norm());
}

// The motion (turn, stretch, slide) that takes d0 to d1 (both from the
// centre): their coordinates about the axis, so any place can be reached;
// none when either lies on the axis.
std::optional<Motion> motion_between(const Eyelid& lid, const Vec3& d0, const Vec3& d1) {
  const double s0 = d0.dot(lid.axis), s1 = d1.dot(lid.axis);
  const Vec3 q0 = d0 - s0 * lid.axis, q1 = d1 - s1 * lid.axis;
  if (!(q0.norm() > 0) || !(q1.norm() > 0)) return std::nullopt;
  return Motion{std::atan2(q0.cross(q1).dot(lid.axis), q0.dot(q1)), q1.norm() / q0.norm() - 1, s1 - s0};
}

// What a full blink still turns over after `unfold`, untangled in the
// closed lid: each lid vertex of such a triangle goes half way to the mean
// of its neighbours' closed places, as Laplacian untangling does, and takes
// the motion that puts it there (turn, stretch and slide are the closed
// place's coordinates about the axis: any place can be reached). A rim
// vertex only slides along the line where the rims meet
// (`meeting_point(s)`, empty where the rims do not close fully), so that
// it still meets the other rim, and only from where they do (the rims'
// ends stay). Nothing goes nearer the eye's centre than
// `lid_limit`, nor than it was. Again, until none turns over or the rounds
// run out. Stiffening alone cannot mend a triangle held by rim vertices
// that a blink lays onto one line in the wrong order, nor skin squeezed
// between the rims. near: lid_triangles.
template <class MeetingPoint>
void untangle(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::unordered_set<int>& rim,
              const std::vector<Eigen::Index>& near, int rounds, double lid_limit, MeetingPoint&& meeting_point) {
  std::unordered_set<int> on_lid;
  for (int v : lid.vertices) on_lid.insert(topo.representative[v]);
  for (int round = 0; round < rounds; ++round) {
    Points x = mesh.vertices;
    blink(x, lid, 1.0);
    std::unordered_set<int> loose;
    for (Eigen::Index t : near)
      if (turned_over(mesh, x, t))
        for (int k = 0; k < 3; ++k) {
          const int r = topo.representative[mesh.triangles(t, k)];
          if (on_lid.count(r)) loose.insert(r);
        }
    if (loose.empty()) return;
    LidValues values(lid, topo);
    for (int r : loose) {
      Vec3 mean = Vec3::Zero();
      int n = 0;
      topo.for_each_neighbour(r, [&](int u) { mean += x.row(u).transpose(), ++n; });
      if (n == 0) continue;
      const Vec3 d0 = mesh.vertices.row(r).transpose() - lid.centre;
      Vec3 d1 = 0.5 * (x.row(r).transpose() + mean / n) - lid.centre;
      if (rim.count(r)) {
        const std::optional<Vec3> on_line = meeting_point(d1.dot(lid.axis));
        if (!on_line || !meeting_point(d0.dot(lid.axis))) continue;
        d1 = *on_line - lid.centre;
      }
      if (const std::optional<Motion> m = motion_between(lid, d0, kept_out(lid, d1, std::min(d0.norm(), lid_limit))))
        values.at[r] = *m;
    }
    values.store(lid, topo, [](int) { return -1.0; });
  }
}

// How far each rim vertex of the lid closed at `closed` may move while
// mending: kCornerGive times the radius where it and its neighbours along
// the rim lie beyond the span eyelid_gap measures (the rims do not close
// fully there, and nothing measured leans on it), else kRimGive times it.
std::unordered_map<int, double> rim_room(const Eyelid& lid, const Points& closed) {
  const std::pair<double, double> span = rims_span(closed, lid);
  auto beyond = [&](double s) { return !measured(s, span); };
  std::unordered_map<int, double> room;
  for (const std::vector<int>* r : {&lid.upper_rim, &lid.lower_rim}) {
    const std::vector<std::pair<double, int>> along = along_axis(closed, *r, lid);
    for (size_t i = 0; i < along.size(); ++i) {
      const bool corner = beyond(along[i].first) && (i == 0 || beyond(along[i - 1].first)) &&
                          (i + 1 == along.size() || beyond(along[i + 1].first));
      room[along[i].second] = (corner ? kCornerGive : kRimGive) * lid.radius;
    }
  }
  return room;
}

// The lid's motions made to take every vertex from rest to `x` where `x`
// differs from `before` (the lid closed as it was); skin beyond the lid
// that moved joins it, with its copies.
void adopt_closed(Eyelid& lid, const Mesh& mesh, const Topology& topo, const Points& before, const Points& x) {
  std::vector<char> on_lid(static_cast<size_t>(topo.vertex_count()), 0);
  for (int v : lid.vertices) on_lid[v] = 1;
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (!on_lid[v] && x.row(topo.representative[v]) != before.row(topo.representative[v])) {
      lid.vertices.push_back(v);
      lid.turn.push_back(0), lid.stretch.push_back(0), lid.slide.push_back(0);
    }
  LidValues values(lid, topo);
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (x.row(v) != before.row(v))
      if (const std::optional<Motion> m = motion_between(lid, mesh.vertices.row(v).transpose() - lid.centre,
                                                         x.row(v).transpose() - lid.centre))
        values.at[v] = *m;
  values.store(lid, topo, [](int) { return -1.0; });
}

// The skin a lid's blink may be mended on: every skin corner of the lid's
// triangles (by representative), and every triangle those corners have
// (moving skin beyond the lid must not turn its other triangles over).
std::pair<std::vector<char>, std::vector<Eigen::Vector3i>> mendable(const Eyelid& lid, const Mesh& mesh,
                                                                     const Topology& topo, const std::vector<char>& skin) {
  std::vector<char> movable(static_cast<size_t>(topo.vertex_count()), 0);
  for (Eigen::Index t : lid_triangles(lid, mesh)) {
    const Eigen::Vector3i c = welded_triangle(mesh, topo, t);
    for (int k = 0; k < 3; ++k) movable[c[k]] = skin[c[k]];
  }
  std::vector<Eigen::Vector3i> tris;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3i c = welded_triangle(mesh, topo, t);
    if (c[0] != c[1] && c[1] != c[2] && c[0] != c[2] && (movable[c[0]] || movable[c[1]] || movable[c[2]]))
      tris.push_back(c);
  }
  return {std::move(movable), std::move(tris)};
}

// Where mending may take vertex v, proposed at d from the centre: no nearer
// the centre than the blink's limit (lid_limit, or kMendClearance off the
// eyeball where that is nearer), nor than it was.
Vec3 kept_off_eyeball(const Eyelid& lid, const Mesh& mesh, const EyelidOptions& o, int v, const Vec3& d) {
  const double limit = std::min(lid_limit(lid, o), (1 + kMendClearance) * lid.radius);
  const double least = std::min((mesh.vertices.row(v).transpose() - lid.centre).norm(), limit);
  return lid.centre + kept_out(lid, d, least);
}

// What still turns over after `untangle`, mended in the closed lid by
// moving corners the least that turns each such triangle back
// (`untangle_triangles`): every skin corner of the lid's triangles, the
// skin just beyond the lid too (at the eye's corners the rims' ends keep
// still, and the triangles between them and the closing rims turn over
// unless the skin round them gives). Under the same limits: nothing nearer
// the centre than the blink's limit (lid_limit, or kMendClearance off the
// eyeball where that is nearer), nor than it was, and a rim vertex only off
// the meeting line, within its room (rim_room), which doubles, up to
// kGiveSteps times, where triangles are still turned over, as long as the
// rims stay within kMendOpens times `most_gap` (or what they were; meet_rims
// closes them after). The Laplacian pass
// mends most; this one those it cannot: triangles lying flat on the
// meeting line with all their corners on the rims, and those at the
// corners.
void untangle_closed(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                     const EyelidOptions& o, double most_gap) {
  if (o.mend_rounds <= 0 || lid.vertices.empty()) return;
  Points x = mesh.vertices;
  blink(x, lid, 1.0);
  const Points before = x;
  const auto [movable, tris] = mendable(lid, mesh, topo, skin);
  std::unordered_map<int, double> room = rim_room(lid, before);
  auto constrain = [&](int v, const Vec3& p) {
    Vec3 d1 = p - lid.centre;
    if (const auto it = room.find(v); it != room.end()) {
      // Off the meeting line, not along it: where the rims run steeply (at
      // the corners) a slide of a few thousandths of R opens a gap to the
      // other rim of a third of a per cent of the IOD.
      const Vec3 met = before.row(v).transpose() - lid.centre;
      Vec3 off = d1 - met;
      off -= off.dot(lid.axis) * lid.axis;
      d1 = met + (off.norm() > it->second ? Vec3(off * (it->second / off.norm())) : off);
    }
    return kept_off_eyeball(lid, mesh, o, v, d1);
  };
  // (room everywhere, 4 times as much, mended 15 -> 6 triangles over ICT's
  // 20 heads, and opened gaps where nothing needed it)
  most_gap = kMendOpens * std::max(most_gap, eyelid_gap(before, lid));
  for (int step = 0;; ++step) {
    const Points last = x;
    untangle_triangles(x, mesh.vertices, tris, movable, constrain, UntangleOptions{UntangleOptions{}.least_area, o.mend_rounds});
    if (step > 0 && eyelid_gap(x, lid) > most_gap) {  // (that room opened the eye: back to the last)
      x = last;
      break;
    }
    if (step == kGiveSteps) break;
    bool widened = false;
    for (const Eigen::Vector3i& t : tris)
      if (faces_back(mesh.vertices, x, t))
        for (int k = 0; k < 3; ++k)
          if (const auto it = room.find(t[k]); it != room.end()) it->second *= 2, widened = true;
    if (!widened) break;
  }
  adopt_closed(lid, mesh, topo, before, x);
}

Eyelid build_eyelid(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                    const std::vector<char>& lid_skin, const std::vector<std::vector<int>>& parts, const Vec3& inner, const Vec3& outer,
                    const HeadFrame& f, const EyelidOptions& o, double most_gap, const Points& finding) {
  Eyelid lid;
  lid.axis = -f.left;  // about the right: a positive turn takes the front up
  place_eyeball(lid, mesh, parts, skin, inner, outer, f);
  std::vector<RimNode> upper, lower;
  if (!find_rims(mesh, finding, topo, lid_skin, f, chart(inner, lid, f), chart(outer, lid, f),
                 lid.centre_from == kFitted, o, upper, lower, lid)) {
    lid.note = "no opening between the lids (the eye is modelled closed): a blink moves nothing";
    return lid;
  }
  const double s_lo = upper.front().s, s_hi = upper.back().s;
  const std::pair<double, double> closes = rims_span(mesh.vertices, lid);
  const double lid_limit = facerig::lid_limit(lid, o);
  std::unordered_set<int> on_rim(lid.upper_rim.begin(), lid.upper_rim.end());
  on_rim.insert(lid.lower_rim.begin(), lid.lower_rim.end());
  // Those close fully, eased in or not: ICT 7614's right upper rim ran from
  // a vertex near the inner corner, eased to a seventh of its turn, to one
  // well inside, and the polyline between them left the eye open 1.5 % IOD
  // where eyelid_gap begins.
  const std::unordered_set<int> bridging = bridging_rim_vertices(mesh.vertices, lid, closes);
  const double e = o.squeeze;
  for (int v = 0; v < topo.vertex_count(); ++v) {
    if (!skin[v]) continue;
    const Vec3 p = mesh.vertices.row(v).transpose();
    if ((p - lid.centre).squaredNorm() >= std::pow(o.outer_reach * lid.radius, 2)) continue;
    const Chart c = chart(p, lid, f);
    if (c.s <= s_lo || c.s >= s_hi || c.r >= o.outer_reach * lid.radius || std::abs(c.theta) > M_PI / 2) continue;
    const auto [tu, ru] = rim_at(upper, c.s);
    const auto [tl, rl] = rim_at(lower, c.s);
    const double opening = tu - tl;
    if (opening <= 0) continue;
    // The rims meet in angle and in distance from the centre (one lid is
    // thicker than the other).
    const double meet = tl + o.meet * opening, r_meet = rl + o.meet * (ru - rl);
    double turn, lift;
    if (on_rim.count(topo.representative[v])) {  // a rim vertex (and its copies) meets the other rim exactly, wherever its own zigzag puts it
      turn = meeting_angle(upper, lower, c.s, o.meet, kMeetSmoothing * lid.radius, s_lo, s_hi).value_or(meet) - c.theta;
      lift = r_meet - c.rho;
    } else if (c.theta >= tu) {
      const double w = fade((c.theta - tu) / o.upper_span);
      turn = -(1 - e) * (1 - o.meet) * opening * w;
      lift = (r_meet - ru) * w;
    } else if (c.theta <= tl) {
      const double w = fade((tl - c.theta) / o.lower_span);
      turn = (1 - e) * o.meet * opening * w;
      lift = (r_meet - rl) * w;
    } else {  // between the rims: closes onto the meeting line
      const double t = (c.theta - tl) / opening;
      turn = (1 - e) * (meet - c.theta);
      lift = (1 - t) * (r_meet - rl) + t * (r_meet - ru);
    }
    // Full within inner_reach, and eased in over the opening's last few per
    // cent at each corner (kEaseIn, within those eyelid_gap leaves out), where
    // it closes over a short way and would fold.
    const double ends = std::min(c.s - closes.first, closes.second - c.s) / (kEaseIn * (closes.second - closes.first));
    const double eased = bridging.count(topo.representative[v]) ? 1.0 : 1 - fade(ends);
    const double reach = fade((c.r / lid.radius - o.inner_reach) / (o.outer_reach - o.inner_reach)) * eased;
    turn *= reach;
    // Matching the rims' distances never takes skin into the eyeball: none
    // goes nearer than the lid surface's own limit, nor nearer at all from inside it.
    const double rho_limit = std::sqrt(std::max(0.0, lid_limit * lid_limit - c.s * c.s));
    lift = std::max(lift * reach, std::min(0.0, rho_limit - c.rho));
    if (std::abs(turn) < 1e-9) continue;
    lid.vertices.push_back(v);
    lid.turn.push_back(turn);
    lid.stretch.push_back(c.rho > 0 ? lift / c.rho : 0.0);
    lid.slide.push_back(0.0);
  }
  smooth_turns(lid, mesh, topo, on_rim, o.smoothing, lid_limit);
  // (one set for both: neither adds lid vertices)
  const std::vector<Eigen::Index> near = lid_triangles(lid, mesh);
  unfold(lid, mesh, topo, on_rim, near, o.unfold_rounds);
  // (the place at s where the rims meet, in the span where they close fully)
  auto meeting_point = [&](double s) -> std::optional<Vec3> {
    if (!measured(s, closes)) return std::nullopt;
    const auto [tu, ru] = rim_at(upper, s);
    const auto [tl, rl] = rim_at(lower, s);
    const double theta = tl + o.meet * (tu - tl), rho = rl + o.meet * (ru - rl);
    return lid.centre + s * lid.axis + rho * (std::cos(theta) * f.front + std::sin(theta) * f.up);
  };
  untangle(lid, mesh, topo, on_rim, near, o.untangle_rounds, lid_limit, meeting_point);
  untangle_closed(lid, mesh, topo, skin, o, most_gap);
  return lid;
}

// The rim's point at s (its vertices ordered by s at x), interpolated.
Vec3 rim_point(const Points& x, const std::vector<std::pair<double, int>>& rim, double s) {
  auto hi = std::lower_bound(rim.begin(), rim.end(), std::make_pair(s, -1));
  if (hi == rim.begin()) return x.row(hi->second).transpose();
  if (hi == rim.end()) return x.row(rim.back().second).transpose();
  const auto lo = hi - 1;
  const double t = hi->first > lo->first ? (s - lo->first) / (hi->first - lo->first) : 0.0;
  return ((1 - t) * x.row(lo->second) + t * x.row(hi->second)).transpose();
}


// The rim's point at s, where beyond its ends the other rim runs on: there
// it runs on to the other rim's end (where the opening's corner is).
Vec3 closing_point(const Points& x, const std::vector<std::pair<double, int>>& rim,
                   const std::vector<std::pair<double, int>>& other, double s) {
  for (const bool first : {true, false}) {
    const auto& end = first ? rim.front() : rim.back();
    const auto& far = first ? other.front() : other.back();
    if (first ? (s < end.first && far.first < end.first) : (s > end.first && far.first > end.first)) {
      const double t = (s - end.first) / (far.first - end.first);
      return ((1 - t) * x.row(end.second) + t * x.row(far.second)).transpose();
    }
  }
  return rim_point(x, rim, s);
}

// The gap between the rims at each rim vertex: from the vertex to the other
// rim's polyline at its place along the axis (closing_point); and at both
// ends of the span eyelid_gap measures, given to each rim's vertex just
// beyond that end (moving it onto the other rim narrows the gap there).
// Between two polylines the gap is largest at a vertex of either or at an
// end of the span, so the largest of these is the exact largest gap.
// eyelid_gap measures across the opening only, its corners left out: there
// the rims already meet on a fine mesh (round the caruncle they run up and
// down, and "across" has no meaning).
// Why the ends: on ICT heads decimated to a seventh a rim has 4-6
// vertices, and the chord from a rim's end at the corner to its next vertex
// a third of the eyeball's radius on ran across the opening where no vertex
// of either rim lay: 13 of the 24 eyes of ICT 7000-7011 at a seventh were
// open 1.1-7.0 % IOD there (12 of them under 1 % measured at the vertices
// alone), and the eyeball showed.
std::vector<RimGap> rim_gaps(const Points& x, const Eyelid& lid) {
  std::vector<RimGap> out;
  if (lid.upper_rim.size() < 2 || lid.lower_rim.size() < 2) return out;
  const auto upper = along_axis(x, lid.upper_rim, lid), lower = along_axis(x, lid.lower_rim, lid);
  const std::pair<double, double> span = rims_span(x, lid);
  for (const auto* rim : {&upper, &lower}) {
    const auto& other = rim == &upper ? lower : upper;
    for (const auto& [s, v] : *rim)
      out.push_back({(x.row(v).transpose() - closing_point(x, other, *rim, s)).norm(), s, v, rim == &upper, measured(s, span)});
  }
  const double trim = kGapTrim * (span.second - span.first);
  for (const bool first : {true, false}) {
    const double end = first ? span.first + trim : span.second - trim;
    const double gap = (closing_point(x, upper, lower, end) - closing_point(x, lower, upper, end)).norm();
    for (const auto* rim : {&upper, &lower}) {
      auto beyond = first ? std::upper_bound(rim->begin(), rim->end(), std::make_pair(end, INT_MAX))
                          : std::lower_bound(rim->begin(), rim->end(), std::make_pair(end, INT_MIN));
      if (first ? beyond == rim->begin() : beyond == rim->end()) continue;  // (rims that do not overlap)
      if (first) --beyond;
      out.push_back({gap, beyond->first, beyond->second, rim == &upper, true});
    }
  }
  return out;
}

// Where the closed eye is still open wider than `most_gap`, the rim vertex
// at the widest gap goes onto the other rim's polyline (all the way, else
// half way; no nearer the centre than the blink's limit), and where that
// turns triangles over they are mended (untangle_triangles: the lid's skin
// and the skin round it, the other rim vertices by up to kMeetGive). Kept
// where it narrows the gaps (the widest no wider, their excess over
// most_gap less, eyelid_gap no wider than most_gap or than it was) and
// turns no more over; then the next widest, each tried once after every
// change. First across the opening (where eyelid_gap measures); then, where
// the closed lid still turns triangles over, at the corners too (beyond its
// end a rim runs on to the other rim's end: closing_point). A rim's end
// beyond the other rim's end (a blunt corner) goes onto that end.
// Why: the rims meet on one line, but each rim's polyline runs straight
// between its own vertices. With a few vertices a rim (decimated ICT heads:
// 4-12), one rim's edges sag 1.1-1.5 % IOD inside the curve the other's
// vertices meet on, and where a blunt corner of the opening stays put (its
// ends are two vertices a fifth of the eyeball's radius apart), the rim
// running up to it is left open 2-2.5 % IOD well inside the span. On clean
// ICT heads the rims round the inner corner left 7318, 7821 and 7822 open
// 1.0-1.5 % IOD. The corners: ICT 7314 and 7320 kept 1-2 triangles turned
// over at a corner, which closing it mends; closing every head's corners
// (ICT's stay open 2-3.5 % IOD there) turned 1-3 triangles over on the way
// to closed on 7 of the 24 heads of the noise table (7004-7008, 7102,
// MakeHuman).
void meet_rims(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
               const EyelidOptions& o, double most_gap) {
  if (lid.vertices.empty()) return;
  Points x = mesh.vertices;
  blink(x, lid, 1.0);
  const Points before = x;
  // (not a structured binding: lambdas below capture both, which C++17 does not allow)
  std::pair<std::vector<char>, std::vector<Eigen::Vector3i>> mend = mendable(lid, mesh, topo, skin);
  std::vector<char>& movable = mend.first;
  std::vector<Eigen::Vector3i>& tris = mend.second;
  std::unordered_set<int> rim;  // by representative
  for (const auto* r : {&lid.upper_rim, &lid.lower_rim})
    for (int v : *r) rim.insert(topo.representative[v]);
  // (the rims' ends need not be lid vertices, nor next to one: their triangles count too)
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3i c = welded_triangle(mesh, topo, t);
    if (c[0] != c[1] && c[1] != c[2] && c[0] != c[2] && !(movable[c[0]] || movable[c[1]] || movable[c[2]]) &&
        (rim.count(c[0]) || rim.count(c[1]) || rim.count(c[2])))
      tris.push_back(c);
  }
  for (int r : rim) movable[r] = skin[r];
  auto folds = [&](const Points& at) {
    return std::count_if(tris.begin(), tris.end(), [&](const Eigen::Vector3i& t) { return faces_back(mesh.vertices, at, t); });
  };
  struct Score {
    double widest = 0, excess = 0;  // over the gaps looked at
    double measured = 0;            // eyelid_gap
  };
  auto score = [&](const Points& at, bool whole) {
    Score out;
    for (const RimGap& g : rim_gaps(at, lid)) {
      if (g.measured) out.measured = std::max(out.measured, g.gap);
      if (whole || g.measured) out.widest = std::max(out.widest, g.gap), out.excess += std::max(0.0, g.gap - most_gap);
    }
    return out;
  };
  Points moved;  // (the closed lid with one rim vertex moved: the other rims give from there)
  auto constrain = [&](int v, const Vec3& p) {
    Vec3 q = p;
    if (rim.count(v)) {
      const Vec3 from = moved.row(v).transpose();
      const double give = kMeetGive * lid.radius;
      if ((q - from).norm() > give) q = from + (q - from) * (give / (q - from).norm());
    }
    return kept_off_eyeball(lid, mesh, o, v, q - lid.centre);
  };
  const double limit = lid_limit(lid, o);
  long folded = folds(x);
  int mends = 0, stuck = 0;
  // Across the opening first; then, where the closed lid still turns
  // triangles over, the corners too, keeping what the first closed.
  for (const bool whole : {false, true}) {
    if (whole && folded == 0) break;
    Score now = score(x, whole);
    auto better = [&](const Score& then) {
      return then.widest <= now.widest && then.excess < now.excess && then.measured <= std::max(most_gap, now.measured);
    };
    std::unordered_set<int> tried;
    // (each vertex tried again after every change, but kMeetTries a rim vertex in all)
    const size_t most_tries = kMeetTries * rim.size();
    size_t tries = 0;
    for (size_t moves = 0; now.widest > most_gap && moves < 2 * rim.size() && tries < most_tries; ++tries) {
      std::optional<RimGap> pick;
      for (const RimGap& g : rim_gaps(x, lid))
        if ((whole || g.measured) && g.gap > most_gap && !tried.count(topo.representative[g.vertex]) &&
            (!pick || g.gap > pick->gap))
          pick = g;
      if (!pick) break;
      const int r = topo.representative[pick->vertex];
      tried.insert(r);
      const auto own = along_axis(x, pick->upper ? lid.upper_rim : lid.lower_rim, lid);
      const auto other = along_axis(x, pick->upper ? lid.lower_rim : lid.upper_rim, lid);
      Vec3 onto = closing_point(x, other, own, pick->s);
      // (a rim's end beyond the other rim's, at a blunt corner: onto that
      // end, where the corner closes; the polyline beyond the other's end
      // runs to this one, so it has no gap of its own)
      for (const bool first : {true, false}) {
        const auto& end = first ? own.front() : own.back();
        const auto& short_end = first ? other.front() : other.back();
        if (end.second == pick->vertex && (first ? short_end.first > end.first : short_end.first < end.first))
          onto = x.row(short_end.second).transpose();
      }
      const double least = std::min((mesh.vertices.row(r).transpose() - lid.centre).norm(), limit);
      // (all the way, else half: where the skin cannot give that much)
      for (double share : {1.0, 0.5}) {
        Points trial = x;
        const Vec3 to = (1 - share) * x.row(r).transpose() + share * onto;
        trial.row(r) = (lid.centre + kept_out(lid, to - lid.centre, least)).transpose();
        Score then = score(trial, whole);
        if (!better(then)) continue;
        // (the skin round it, the other rim vertices a little, give where that
        // turns triangles over, within the budget)
        if (folds(trial) > folded) {
          if (mends == kMeetMends || stuck == kMeetStuck) continue;
          ++mends;
          moved = trial;
          const char keep = movable[r];
          movable[r] = 0;
          const UntangleOptions mending{UntangleOptions{}.least_area, o.mend_rounds};
          if (untangle_triangles(trial, mesh.vertices, tris, movable, constrain, mending) > 0) ++stuck;
          movable[r] = keep;
          then = score(trial, whole);
          if (!better(then)) continue;
        }
        const long folded_then = folds(trial);
        if (folded_then > folded) continue;
        x = std::move(trial);
        now = then;
        folded = folded_then;
        tried.clear();
        ++moves;
        break;
      }
    }
  }
  adopt_closed(lid, mesh, topo, before, x);
}

// Each rim vertex of x (and its copies) moved straight out from the eye's
// centre to as far from it as the other rim's polyline at its place
// (closing_point), where that is farther, until neither rim moves (at most
// kMatchRounds rounds): where one rim went out and the other not, the rims
// part by the difference, and meet again.
void match_rims_outwards(Points& x, const Eyelid& lid, const Topology& topo) {
  for (int round = 0; round < kMatchRounds; ++round) {
    bool moved = false;
    const auto upper = along_axis(x, lid.upper_rim, lid), lower = along_axis(x, lid.lower_rim, lid);
    for (const auto* rim : {&upper, &lower})
      for (const auto& [s, v] : *rim) {
        const int r = topo.representative[v];
        const Vec3 d = x.row(r).transpose() - lid.centre;
        const double want = (closing_point(x, rim == &upper ? lower : upper, *rim, s) - lid.centre).norm();
        if (want > d.norm() * (1 + 1e-9) && d.norm() > 0) x.row(r) = (lid.centre + d * (want / d.norm())).transpose(), moved = true;
      }
    if (!moved) break;
    for (int v = 0; v < topo.vertex_count(); ++v) x.row(v) = x.row(topo.representative[v]);
  }
}

// The closed lid pushed straight out from the eye's centre where the
// eyeball would show through it: along the ray from the centre through
// each eyeball vertex seen through the opening at rest (no lid skin in
// front of it), the closed lid's outermost triangle must lie lid_clearance
// * R beyond the vertex (kCoverSlack short of it will do). The lid corners
// of a triangle lying nearer go out so far that the crossing goes out by
// the shortfall, and the rims then as far as each other
// (match_rims_outwards), for up to kCoverRounds
// rounds; where that turns triangles over, the skin round them gives
// (untangle_triangles, as in meet_rims), and a round that still turns more
// over than before, or leaves the eye open wider than `most_gap` (or than
// it was), is halved, down to kCoverLeastShare of it, else the pushing
// stops. Going straight out from the centre keeps every vertex's
// direction, so a triangle facing away from the eye mostly still does. Only
// with an eyeball part (a guessed sphere has nothing to show).
// Why: the lids' limit (lid_limit) holds their vertices off the fitted
// sphere, but between the vertices a triangle is a chord, and the cornea
// bulges past the sphere (ICT's to 1.08-1.17 R). On ICT heads decimated to
// a seventh, the closed lids' chords passed 0.02-0.1 R inside the cornea,
// and it showed through them. Pushed and then met, a coarse test lid's
// rims closed to 1.3 % of its IOD; met, pushed and met again, to 0.7 %
// (build_eyelids; a second push, held to the gap, takes out again what the
// second meeting draws back in).
void cover_eyeball(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                   const std::vector<std::vector<int>>& parts, const HeadFrame& f, const EyelidOptions& o,
                   double most_gap) {
  if (lid.vertices.empty() || lid.eyeball_parts.empty()) return;
  // (not a structured binding: the lambdas below capture it, which C++17 does not allow)
  const std::pair<std::vector<char>, std::vector<Eigen::Vector3i>> mend = mendable(lid, mesh, topo, skin);
  const std::vector<char>& movable = mend.first;
  const std::vector<Eigen::Vector3i>& tris = mend.second;
  auto constrain = [&](int v, const Vec3& p) { return kept_off_eyeball(lid, mesh, o, v, p - lid.centre); };
  std::vector<Vec3> ahead;  // (the eyeball's vertices in front, as directions from the centre)
  std::vector<double> far;  // (and their distances)
  for (int part : lid.eyeball_parts)
    for (int v : parts[static_cast<size_t>(part)]) {
      const Vec3 d = mesh.vertices.row(v).transpose() - lid.centre;
      if (d.dot(f.front) > 0) ahead.push_back(d.normalized()), far.push_back(d.norm());
    }
  // The rays cast at the closed lid: through those seen at rest, each with
  // how far out along it the closed lid must pass.
  std::vector<Vec3> directions;
  std::vector<double> need;
  const RadialRays at_rest(lid.centre, lid.axis, f.front, mesh.vertices, tris, ahead);
  for (size_t i = 0; i < ahead.size(); ++i) {
    if (at_rest.outermost(ahead[i])) continue;  // (behind the lids, or showing through them as modelled)
    directions.push_back(ahead[i]);
    need.push_back(far[i] + o.lid_clearance * lid.radius);
  }
  std::vector<char> on_lid(static_cast<size_t>(topo.vertex_count()), 0);
  for (int v : lid.vertices) on_lid[topo.representative[v]] = 1;
  auto folds = [&](const Points& at) {
    return std::count_if(tris.begin(), tris.end(), [&](const Eigen::Vector3i& t) { return faces_back(mesh.vertices, at, t); });
  };
  Points x = mesh.vertices;
  blink(x, lid, 1.0);
  const Points before = x;
  const long folded = folds(x);
  for (int round = 0; round < kCoverRounds; ++round) {
    std::vector<double> push(static_cast<size_t>(topo.vertex_count()), 0.0);  // by representative
    const RadialRays closed(lid.centre, lid.axis, f.front, x, tris, directions);
    bool any = false;
    for (size_t i = 0; i < directions.size(); ++i) {
      const std::optional<RadialHit> hit = closed.outermost(directions[i]);
      // (none: between the rims, or beyond where they meet)
      if (!hit || hit->distance >= need[i] - kCoverSlack * lid.radius) continue;
      // (the lid's corners go out so far that the crossing goes out by the shortfall)
      double weight = 0;
      for (int k = 0; k < 3; ++k) weight += on_lid[topo.representative[tris[hit->triangle][k]]] ? hit->weights[k] : 0.0;
      if (weight <= 0) continue;
      const double out = (need[i] - hit->distance) / std::max(weight, kCoverLeast);
      for (int k = 0; k < 3; ++k) {
        const int r = topo.representative[tris[hit->triangle][k]];
        if (on_lid[r]) push[r] = std::max(push[r], out), any = true;
      }
    }
    if (!any) break;
    const double widest = std::max(most_gap, eyelid_gap(x, lid));
    bool taken = false;
    for (double share = 1; share >= kCoverLeastShare && !taken; share *= 0.5) {
      Points trial = x;
      for (int v = 0; v < topo.vertex_count(); ++v) {
        const double out = share * push[topo.representative[v]];
        const Vec3 d = x.row(v).transpose() - lid.centre;
        if (out > 0 && d.norm() > 0) trial.row(v) = (lid.centre + d * ((d.norm() + out) / d.norm())).transpose();
      }
      match_rims_outwards(trial, lid, topo);
      if (folds(trial) > folded)  // (the skin round it gives, as meet_rims lets it)
        untangle_triangles(trial, mesh.vertices, tris, movable, constrain, UntangleOptions{UntangleOptions{}.least_area, o.mend_rounds});
      if (folds(trial) > folded || eyelid_gap(trial, lid) > widest) continue;
      x = std::move(trial);
      taken = true;
    }
    if (!taken) break;
  }
  adopt_closed(lid, mesh, topo, before, x);
}


// The lid of the other eye as the mirror image of `lid`, across the plane:
// on a mirror-symmetric skin both eyes then close alike to the last digit,
// where each built on its own drifts apart (a threshold lets a rim vertex in
// on one side only, and the unfolding amplifies any difference). A mirror
// across a plane square to the turns' axis keeps each turn about that axis
// and each distance from it, so turns and stretches carry over as they are.
// Each skin vertex on the other side takes the values of the lid vertex
// nearest its mirror image, within half a median edge (the mirror pairs the
// skin's vertices to a small fraction of an edge).
Eyelid mirrored_lid(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                    const std::vector<char>& lid_skin, const Eyelid& lid, const ExactMirror& m) {
  Eyelid out;
  out.centre = reflect(lid.centre, m);
  out.axis = lid.axis;
  out.radius = lid.radius;
  out.centre_from = lid.centre_from;
  out.note = lid.note;
  const double edge = median_edge_length(mesh, topo, skin);
  if (lid.vertices.empty() || !(edge > 0)) return out;
  // The nearest skin vertex, of the lid's own surface for a vertex on it
  // and of the other pieces for one on those where there is one that near:
  // film heads' shells lie a fraction of an edge off the lid margins and are
  // not symmetric, so the nearest may be a shell's vertex whose turn is not
  // the lid's. (Any skin vertex: one next to the lid but off it must not
  // take a lid vertex's turn.)
  std::vector<int> of[2];
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (skin[v]) of[lid_skin[v] ? 1 : 0].push_back(v);
  const SpatialGrid grids[2] = {SpatialGrid(positions(mesh, of[0]), edge), SpatialGrid(positions(mesh, of[1]), edge)};
  std::unordered_map<int, size_t> on_lid;  // representative -> a lid index
  for (size_t i = 0; i < lid.vertices.size(); ++i) on_lid.emplace(topo.representative[lid.vertices[i]], i);
  const double side = (lid.centre - m.point).dot(m.normal);
  std::unordered_map<int, int> image;  // a lid vertex's representative -> its mirror image's
  for (int v = 0; v < topo.vertex_count(); ++v) {
    const Vec3 p = mesh.vertices.row(v).transpose();
    if (!skin[v] || (p - m.point).dot(m.normal) * side >= 0) continue;
    int kind = lid_skin[v] ? 1 : 0;
    int k = of[kind].empty() ? -1 : grids[kind].nearest(reflect(p, m), 0.5 * edge);
    if (k < 0 && !of[1 - kind].empty()) k = grids[kind = 1 - kind].nearest(reflect(p, m), 0.5 * edge);
    if (k < 0) continue;
    const auto it = on_lid.find(topo.representative[of[kind][static_cast<size_t>(k)]]);
    if (it == on_lid.end()) continue;
    out.vertices.push_back(v);
    out.turn.push_back(lid.turn[it->second]);
    out.stretch.push_back(lid.stretch[it->second]);
    out.slide.push_back(-lid.slide[it->second]);  // (the mirror reverses the way along the axis)
    image.emplace(it->first, topo.representative[v]);
  }
  for (const auto& [from, to] : {std::pair{&lid.upper_rim, &out.upper_rim}, std::pair{&lid.lower_rim, &out.lower_rim}}) {
    for (int v : *from)
      if (const auto it = image.find(topo.representative[v]); it != image.end()) to->push_back(it->second);
    // (in order along the axis: the mirror reverses it)
    std::reverse(to->begin(), to->end());
  }
  return out;
}

// Eyelid::hold_vertices and hold: all of the pull on the rims, between them
// (in their common span along the axis) and within hold_band * R of a rim
// vertex, for the closed lid lies squeezed there and any uneven pull folds
// it; fading (raised cosine) to none at hold_gone * R (below the lower rim
// hold_gone_below * R), and with the distance from the centre as the turns
// do (inner_reach to outer_reach).
// Then `smoothing` rounds of averaging with the neighbours (0 beyond), the
// rims held. ICT 7000-7011 and 7100-7107, the scan, the sample head, the
// mask and MakeHuman, every expression with a full blink (folds): holds
// fading with the angle beyond the rims, as the turns do, and ending where
// the turns end at the corners 147 (the closed lid lies squeezed round the
// corners); by the distance from the rims over 0.3-0.9 R 13, 0.5-1.2 R 6,
// all in disgust (the levators bunch the skin beside the nose, and a hold
// fading there folds it); and below the lower rim to 0.7 R 3 (0.65: 2,
// 0.75: 2, 0.8: 5, 0.9: 14). On ICT 7200-7223 and 7800-7823, not looked at
// while choosing, that last step took the heads failing from 20 to 8 (5 of
// those fail their blink or expression alone). Holding only the pull of
// muscles that part the rims left eyes open (4.4 % IOD: they part them in
// part) and the cheeks pushed the lower lid into the closed one (smile: 38).
void hold_back(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::vector<char>& skin, const HeadFrame& f,
               const EyelidOptions& o) {
  if (lid.upper_rim.size() < 2 || lid.lower_rim.size() < 2) return;
  const Points& x = mesh.vertices;
  const std::pair<double, double> span = rims_span(x, lid);
  // the rims through all their vertices (their zigzag kept), for rim_at
  auto nodes = [&](const std::vector<int>& rim) {
    std::vector<RimNode> out;
    for (int v : rim) {
      const Chart c = chart(x.row(v).transpose(), lid, f);
      out.push_back({c.s, c.theta, c.rho, v});
    }
    std::sort(out.begin(), out.end(), [](const RimNode& a, const RimNode& b) { return a.s < b.s; });
    return out;
  };
  const std::vector<RimNode> upper = nodes(lid.upper_rim), lower = nodes(lid.lower_rim);
  auto theta_at = [](const std::vector<RimNode>& rim, double s) { return rim_at(rim, s).first; };
  std::unordered_set<int> rim;
  std::vector<Vec3> rim_points;
  for (const auto* r : {&lid.upper_rim, &lid.lower_rim})
    for (int v : *r) rim.insert(topo.representative[v]), rim_points.push_back(x.row(v).transpose());
  const SpatialGrid near_rim(rim_points, std::max(o.hold_gone, o.hold_gone_below) * lid.radius);
  const int n = topo.vertex_count();
  std::vector<double> at(static_cast<size_t>(n), 0.0);
  std::vector<int> held;  // representatives
  for (int v = 0; v < n; ++v) {
    if (!skin[v] || topo.representative[v] != v) continue;
    const Vec3 p = x.row(v).transpose();
    if ((p - lid.centre).squaredNorm() >= std::pow(o.outer_reach * lid.radius, 2)) continue;
    const Chart c = chart(p, lid, f);
    if (std::abs(c.theta) > M_PI / 2) continue;
    double hold = 1;
    const bool between = c.s > span.first && c.s < span.second && c.theta <= theta_at(upper, c.s) &&
                         c.theta >= theta_at(lower, c.s);
    if (!rim.count(v) && !between) {
      const bool below = c.theta < theta_at(lower, std::clamp(c.s, span.first, span.second));
      const double gone = below ? o.hold_gone_below : o.hold_gone;
      const int k = near_rim.nearest(p, gone * lid.radius);
      const double d = k < 0 ? gone : (p - near_rim.point(k)).norm() / lid.radius;
      hold = fade((d - o.hold_band) / (gone - o.hold_band));
    }
    hold *= fade((c.r / lid.radius - o.inner_reach) / (o.outer_reach - o.inner_reach));
    if (hold > 0) at[v] = hold, held.push_back(v);
  }
  for (int k = 0; k < o.smoothing; ++k) {
    std::vector<double> next = at;
    for (int v : held) {
      if (rim.count(v)) continue;
      double sum = 0;
      int count = 0;
      topo.for_each_neighbour(v, [&](int u) { sum += at[u], ++count; });
      if (count) next[v] = 0.5 * (at[v] + sum / count);
    }
    at = std::move(next);
  }
  for (int v = 0; v < n; ++v) {
    const double h = at[topo.representative[v]];
    if (skin[v] && h > 1e-6) lid.hold_vertices.push_back(v), lid.hold.push_back(h);
  }
}

// The lids' own surface: the skin's largest part before welding. Film heads
// weld eye occlusion shells, tear lines and lashes to the lid margins (ICT's
// do), and a shell across the opening would hide it; as modelled those are
// separate pieces. A mesh whose triangles are not shared before welding (a
// triangle soup) keeps the welded skin.
std::vector<char> lid_surface(const Mesh& mesh, const std::vector<char>& skin) {
  int parts = 0;
  const std::vector<int> part = unwelded_parts(mesh, &parts);
  std::vector<int> count(static_cast<size_t>(parts), 0);
  int skin_count = 0;
  for (size_t v = 0; v < part.size(); ++v)
    if (skin[v]) ++count[static_cast<size_t>(part[v])], ++skin_count;
  const int main = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  if (2 * count[static_cast<size_t>(main)] < skin_count) return skin;
  std::vector<char> lid(skin.size(), 0);
  for (size_t v = 0; v < part.size(); ++v) lid[v] = skin[v] && part[v] == main;
  return lid;
}

}  // namespace

// Eyelid::widen_turn: the full blink's turns, made to turn as one piece
// where opening the eye by `widest` (a blink of -widest, turns alone) would
// turn a triangle over: its corners off the rims take the mean turn of its
// rim corners, a triangle with none the mean of its corners (skin off the
// lid stays, and counts as 0); a vertex in several such triangles the mean
// of what they ask. Again, until none turns over or unfold_rounds run out;
// then as many rounds more with the rims evened out too (the rims need not
// meet anything when the eye opens, and at the corners, where the turns ease
// in, two rim vertices an edge apart can turn 2 and 72 degrees: ICT 7011).
// The round with the fewest folds is kept.
// Why: the turns fall from the rim to the lid's margin behind it (ICT 7000:
// 36 degrees on the upper rim, 22-29 on the margin a hundredth of the
// eyeball's radius inside it), which closing takes in its stride; opening
// the other way, the rim swung past the margin, and ARKit's eyeWide (a
// blink of -0.25) turned 12-15 triangles of the upper lid's margin over on
// ICT 7000-7002. Stretch and slide played no part (without them, 11-16).
void widen(Eyelid& lid, const Mesh& mesh, const Topology& topo, const EyelidOptions& o) {
  lid.widen_turn.clear();
  if (lid.vertices.empty()) return;
  std::vector<double> turn(static_cast<size_t>(topo.vertex_count()), 0.0);  // by representative
  std::vector<char> on_lid(static_cast<size_t>(topo.vertex_count()), 0);
  for (size_t i = 0; i < lid.vertices.size(); ++i) {
    turn[topo.representative[lid.vertices[i]]] = lid.turn[i];
    on_lid[topo.representative[lid.vertices[i]]] = 1;
  }
  std::unordered_set<int> rim;
  for (const auto* r : {&lid.upper_rim, &lid.lower_rim})
    for (int v : *r) rim.insert(topo.representative[v]);
  const std::vector<Eigen::Index> near = lid_triangles(lid, mesh);
  auto folded = [&](const std::vector<double>& turns) {
    Points x = mesh.vertices;
    for (int v : lid.vertices) {
      const Vec3 d = mesh.vertices.row(v).transpose() - lid.centre;
      x.row(v) = (lid.centre + Eigen::AngleAxisd(-o.widest * turns[topo.representative[v]], lid.axis) * d).transpose();
    }
    std::vector<Eigen::Index> out;
    for (Eigen::Index t : near)
      if (turned_over(mesh, x, t)) out.push_back(t);
    return out;
  };
  const std::vector<double> best =
      even_out_folds(
          turn, mesh, topo, [&](int r) { return !on_lid[r]; }, [&](int r) { return rim.count(r) > 0; }, folded,
          2 * o.unfold_rounds, o.unfold_rounds)
          .first;
  for (int v : lid.vertices) lid.widen_turn.push_back(best[topo.representative[v]]);
}

// Eyelid::path_vertices and path_offsets: at each knot (a blink of 1/4,
// 1/2, 3/4) what still turns over is mended (untangle_triangles on the lid's
// skin and the ring round it, nothing nearer the centre than the closed lid
// may go), and the vertices moved keep the offsets.
// Why: the full blink folds nothing, but each vertex turns, stretches and
// slides along its own way there, and the slides and stretches that mend
// the closed lid (up to a fifth of the eyeball's radius) took some across
// their neighbours' ways: mid-blink, 1-6 triangles of the upper lid turned
// over on 11 of 23 heads (ICT 7000-7011 and 7100-7107, MakeHuman), and on 14
// of 192 ICT heads in ARKit's eyeSquint (a blink of 0.2).
void mend_path(Eyelid& lid, const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
               const EyelidOptions& o) {
  lid.path_vertices.clear();
  lid.path_offsets.clear();
  lid.path_knots = kPathKnots;
  if (o.mend_rounds <= 0 || lid.vertices.empty()) return;
  const auto [movable, tris] = mendable(lid, mesh, topo, skin);
  auto constrain = [&](int v, const Vec3& p) { return kept_off_eyeball(lid, mesh, o, v, p - lid.centre); };
  // Only the lid's vertices and the skin that may mend change: those go
  // back to rest for each knot, and only the mendable ones' offsets are
  // kept (copying and subtracting the whole mesh at each of 15 knots cost
  // an ICT head's rig as much as the mending).
  const int n = topo.vertex_count();
  std::vector<int> mended, index(static_cast<size_t>(n), -1), reset(lid.vertices);
  for (int v = 0; v < n; ++v) {
    const int r = topo.representative[v];
    if (!movable[r]) continue;
    reset.push_back(v);
    if (r == v) index[v] = static_cast<int>(mended.size()), mended.push_back(v);
  }
  const size_t m = mended.size();
  std::vector<Vec3> moved(m * static_cast<size_t>(lid.path_knots)), before(m);  // moved[k * m + i]
  Points x = mesh.vertices;
  for (int k = 0; k < lid.path_knots; ++k) {
    for (int v : reset) x.row(v) = mesh.vertices.row(v);
    blink(x, lid, double(k + 1) / (lid.path_knots + 1));
    for (size_t i = 0; i < m; ++i) before[i] = x.row(mended[i]).transpose();
    if (std::any_of(tris.begin(), tris.end(), [&](const Eigen::Vector3i& t) { return faces_back(mesh.vertices, x, t); }))
      untangle_triangles(x, mesh.vertices, tris, movable, constrain, UntangleOptions{UntangleOptions{}.least_area, o.mend_rounds});
    for (size_t i = 0; i < m; ++i) moved[static_cast<size_t>(k) * m + i] = x.row(mended[i]).transpose() - before[i];
  }
  for (int v = 0; v < n; ++v) {
    const int i = index[static_cast<size_t>(topo.representative[v])];
    if (i < 0) continue;
    bool any = false;
    for (int k = 0; k < lid.path_knots; ++k) any |= moved[static_cast<size_t>(k) * m + static_cast<size_t>(i)].squaredNorm() > 0;
    if (!any) continue;
    lid.path_vertices.push_back(v);
    for (int k = 0; k < lid.path_knots; ++k) lid.path_offsets.push_back(moved[static_cast<size_t>(k) * m + static_cast<size_t>(i)]);
  }
}

EyelidRig build_eyelids(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin, const Landmarks& l,
                        const HeadFrame& f, const EyelidOptions& o, const ExactMirror* mirror, const Points* finding) {
  const Points& found_at = finding ? *finding : mesh.vertices;
  for (Landmark k : {Landmark::eye_inner_L, Landmark::eye_outer_L, Landmark::eye_inner_R, Landmark::eye_outer_R})
    if (!l[k].found)
      throw InputError(std::string("the eyelids need the eye corners; ") + landmark_name(k) + " is missing");
  const auto parts = vertices_by_part(topo);
  const std::vector<char> lid_skin = lid_surface(mesh, skin);
  const double most_gap = o.mend_gap * (l[Landmark::eye_outer_L].position - l[Landmark::eye_outer_R].position).norm();
  EyelidRig rig;
  rig.left = build_eyelid(mesh, topo, skin, lid_skin, parts, l[Landmark::eye_inner_L].position,
                          l[Landmark::eye_outer_L].position, f, o, most_gap, found_at);
  if (mirror && !rig.left.vertices.empty()) {
    Eyelid own;  // (only for its eyeball's parts: what never moves)
    place_eyeball(own, mesh, parts, skin, l[Landmark::eye_inner_R].position, l[Landmark::eye_outer_R].position, f);
    rig.right = mirrored_lid(mesh, topo, skin, lid_skin, rig.left, *mirror);
    rig.right.eyeball_parts = own.eyeball_parts;
    // (a mirror-image skin may still be triangulated otherwise on this side)
    untangle_closed(rig.right, mesh, topo, skin, o, most_gap);
  } else {
    rig.right = build_eyelid(mesh, topo, skin, lid_skin, parts, l[Landmark::eye_inner_R].position,
                             l[Landmark::eye_outer_R].position, f, o, most_gap, found_at);
  }
  for (Eyelid* lid : {&rig.left, &rig.right}) {
    // (the rims meet; go out, and may part a little; meet again, which
    // draws them a little back in; and go out again, held met)
    meet_rims(*lid, mesh, topo, skin, o, most_gap);
    cover_eyeball(*lid, mesh, topo, skin, parts, f, o, HUGE_VAL);
    meet_rims(*lid, mesh, topo, skin, o, most_gap);
    cover_eyeball(*lid, mesh, topo, skin, parts, f, o, most_gap);
    hold_back(*lid, mesh, topo, skin, f, o);
    widen(*lid, mesh, topo, o);
    mend_path(*lid, mesh, topo, skin, o);
  }
  return rig;
}

namespace {

// Lid vertex i (lid.vertices[i]) of x blinked by `amount`.
void blink_vertex(Points& x, const Eyelid& lid, size_t i, double amount) {
  const int v = lid.vertices[i];
  const Vec3 d = x.row(v).transpose() - lid.centre;
  if (amount < 0) {
    const double turn = lid.widen_turn.empty() ? lid.turn[i] : lid.widen_turn[i];
    x.row(v) = (lid.centre + Eigen::AngleAxisd(amount * turn, lid.axis) * d).transpose();
    return;
  }
  const Eigen::AngleAxisd turn(amount * lid.turn[i], lid.axis);
  const double along = d.dot(lid.axis);
  x.row(v) = (lid.centre + (along + amount * lid.slide[i]) * lid.axis +
              (1 + amount * lid.stretch[i]) * (turn * (d - along * lid.axis)))
                 .transpose();
}

// The path offsets at `amount` (linear between the knots, none at 0 and 1
// and beyond) added to x.
void add_path(Points& x, const Eyelid& lid, double amount) {
  if (!(amount > 0 && amount < 1) || lid.path_vertices.empty()) return;
  const int n = lid.path_knots;
  const double at = amount * (n + 1);
  const int k = std::min(static_cast<int>(at), n);  // between knots k and k + 1 (0 and n + 1: none)
  const double t = at - k;
  for (size_t i = 0; i < lid.path_vertices.size(); ++i) {
    const Vec3* knots = &lid.path_offsets[i * static_cast<size_t>(n)];
    const Vec3 from = k >= 1 ? knots[k - 1] : Vec3::Zero(), to = k < n ? knots[k] : Vec3::Zero();
    x.row(lid.path_vertices[i]) += ((1 - t) * from + t * to).transpose();
  }
}

}  // namespace

void blink(Points& x, const Eyelid& lid, double amount) {
  if (amount == 0) return;
  for (size_t i = 0; i < lid.vertices.size(); ++i) blink_vertex(x, lid, i, amount);
  add_path(x, lid, amount);
}

void blink_over(Points& x, const Points& rest, const Eyelid& lid, double amount) {
  if (amount == 0) return;
  for (size_t i = 0; i < lid.hold_vertices.size(); ++i) {
    const int v = lid.hold_vertices[i];
    x.row(v) = rest.row(v) + pull_kept(lid, i, amount) * (x.row(v) - rest.row(v));
  }
  for (size_t i = 0; i < lid.vertices.size(); ++i) {
    const int v = lid.vertices[i];
    const Eigen::RowVector3d pull = x.row(v) - rest.row(v);
    x.row(v) = rest.row(v);
    blink_vertex(x, lid, i, amount);
    x.row(v) += pull;
  }
  add_path(x, lid, amount);
}

double eyelid_gap(const Points& x, const Eyelid& lid) {
  double gap = 0;
  for (const RimGap& g : rim_gaps(x, lid))
    if (g.measured) gap = std::max(gap, g.gap);
  return gap;
}

}  // namespace facerig
