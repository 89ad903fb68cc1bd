#include "facerig/unfold_field.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace facerig {
namespace {

// Each round takes a folding corner part of the way to its neighbours'
// mean and moves it a little less: averaging alone evens out a spike, but
// leaves a field that changes at an even rate as it is, and such a field
// still folds a triangle lying steeply across it (inside the upper lip:
// ICT 7009's levator labii superioris, when its cone was 20 degrees).
constexpr double kDamping = 0.8;
// A triangle whose height over its longest side is under this share of that
// side is a sliver (twice the area under kSliver * longest^2): an
// equilateral one stands at 0.87; 0.2 % of the scan's triangles, 0.02 % of
// ICT's and 1.1 % of the sample head's are slivers, and the cheek sliver of
// ICT 7008 decimated to a seventh stands at 0.027.
constexpr double kSliver = 0.05;
// With fields held the others give way alone, and a field held may already
// turn a triangle nearly edge-on, so that the others must reach almost
// nothing there. Damped by kDamping each round, a corner only fell to two
// thirds of its neighbours' mean (those a ring further out are not eased),
// and on ICT 7000 decimated to a third a smile kept folding a cheek triangle
// on the zygomatic major's; so then the damping compounds round by round.
// Without fields held it compounds too, after `rounds` rounds at kDamping
// that left folds, but only at a field's edge (a corner with a neighbour
// the field does not reach): there a corner settles at a share of its
// neighbours' mean, and a sliver of a noisy scan (noise of a tenth of a
// percent of the head's size: the sample head's orbicularis oris, a sliver
// 0.4 % as high as long) turned over under even that. Compounding inside a
// field dug into it (ICT 7010's smile: a mouth corner rose 1 % IOD, not 10),
// so it does so only after `rounds` more rounds that still left folds, for
// `rounds` rounds at most: a dent is better than a fold. Two thin triangles
// fanned at a cone's edge on ICT 7002 decimated to a quarter (levator labii
// superioris) and a near-sliver inside the mouth's corner on ICT 7003 at a
// seventh (the outer orbicularis oris) settled, evened out, where each
// still turned over; compounded, they went within 3 rounds.
struct Damping {
  double inside = 1, edge = 1;  // 1 while only evening out
};
Damping damping(int round, int rounds, bool any_held) {
  if (round < rounds) return {};
  if (any_held) return {std::pow(kDamping, round - rounds + 1), std::pow(kDamping, round - rounds + 1)};
  if (round < 3 * rounds)
    return {kDamping, round < 2 * rounds ? kDamping : std::pow(kDamping, round - 2 * rounds + 1)};
  const double compounded = std::pow(kDamping, round - 3 * rounds + 1);
  return {compounded, compounded};
}

}  // namespace

int unfold_fields(const std::vector<MuscleField*>& fields, const Mesh& mesh, const Topology& topo, int rounds,
                  size_t held) {
  return unfold_fields(fields, std::vector<double>(fields.size(), 1.0), mesh, topo, rounds, held);
}

int unfold_fields(const std::vector<MuscleField*>& fields, const std::vector<double>& contractions, const Mesh& mesh,
                  const Topology& topo, int rounds, size_t held, const AfterFields& then) {
  // Displacements by representative (copies of one position share them),
  // in slots: slot[r] is r's place in reps, -1 off every field; own[m][s]
  // is field m's displacement there (zero where m does not reach: `reaches`).
  std::vector<int> slot(static_cast<size_t>(topo.vertex_count()), -1), reps;
  for (const MuscleField* f : fields)
    for (int v : f->vertices) {
      const int r = topo.representative[v];
      if (slot[r] >= 0) continue;
      slot[r] = static_cast<int>(reps.size());
      reps.push_back(r);
    }
  const size_t n = reps.size(), k_fields = fields.size();
  std::vector<std::vector<Vec3>> own(k_fields, std::vector<Vec3>(n, Vec3::Zero()));
  std::vector<std::vector<char>> reaches(k_fields, std::vector<char>(n, 0));
  for (size_t m = 0; m < k_fields; ++m)
    for (size_t i = 0; i < fields[m]->vertices.size(); ++i) {
      const size_t s = static_cast<size_t>(slot[topo.representative[fields[m]->vertices[i]]]);
      if (reaches[m][s]) continue;
      reaches[m][s] = 1;
      own[m][s] = fields[m]->displacement[i];
    }
  std::vector<Vec3> total(n, Vec3::Zero());  // the fields' sum
  for (size_t m = 0; m < k_fields; ++m)
    for (size_t s = 0; s < n; ++s) total[s] += contractions[m] * own[m][s];
  std::vector<int> reached;  // triangles with a corner in a field, each once
  std::vector<char> listed(static_cast<size_t>(mesh.triangles.rows()), 0);
  for (int r : reps)
    for (int k = topo.face_offsets[r]; k < topo.face_offsets[r + 1]; ++k)
      if (!listed[topo.faces[k]]) {
        listed[topo.faces[k]] = 1;
        reached.push_back(topo.faces[k]);
      }
  enum class At { rest, then_alone, posed };
  auto corner = [&](int t, int k, At at) {
    const int v = mesh.triangles(t, k);
    Vec3 p = mesh.vertices.row(v).transpose();
    const int s = slot[topo.representative[v]];
    if (at == At::posed && s >= 0) p += total[static_cast<size_t>(s)];
    return at != At::rest && then ? then(v, p) : p;
  };
  auto normal = [&](int t, At at) {
    const Vec3 a = corner(t, 0, at);
    return Vec3((corner(t, 1, at) - a).cross(corner(t, 2, at) - a));
  };
  std::vector<Vec3> before(reached.size());
  for (size_t i = 0; i < reached.size(); ++i) before[i] = normal(reached[i], At::rest);
  // (what `then` turns over on its own stays out of it: a zero rest normal does)
  if (then)
    for (size_t i = 0; i < reached.size(); ++i)
      if (before[i].dot(normal(reached[i], At::then_alone)) <= 0) before[i] = Vec3::Zero();
  auto folded = [&] {
    std::vector<int> out;
    for (size_t i = 0; i < reached.size(); ++i)
      if (before[i].squaredNorm() > 0 && before[i].dot(normal(reached[i], At::posed)) <= 0) out.push_back(reached[i]);
    return out;
  };
  std::vector<int> folds = folded();
  // The fewest folds seen, and the fields then. Easing one fold can fold
  // triangles elsewhere, and chasing those can leave more than there were:
  // on ICT 7301 zygomatic major with risorius folded 1 cheek triangle;
  // chased, they ended up damped to a quarter at the mouth corner, and
  // still folded 3 triangles there.
  size_t fewest = folds.size();
  std::vector<std::vector<Vec3>> fewest_own = own;
  // Evened out first; damped (with the ring round each corner, so the dip
  // has no step at its edge) only where that leaves folds. Each field is
  // eased on its own vertices only, with its own neighbours' values: easing
  // is linear, so their sum is eased alike, and no field spreads.
  std::vector<char> eased(n);
  std::vector<int> next_slot;  // the eased slots, and their new values k_fields at a time
  std::vector<Vec3> next_value, sum(k_fields);
  std::vector<char> at_edge(k_fields);
  for (int round = 0; round < 4 * rounds && !folds.empty(); ++round) {
    const Damping damp = damping(round, rounds, held > 0);
    next_slot.clear();
    next_value.clear();
    std::fill(eased.begin(), eased.end(), 0);
    auto ease = [&](int r) {
      const int s = slot[r];
      if (s < 0 || eased[static_cast<size_t>(s)]) return;
      eased[static_cast<size_t>(s)] = 1;
      std::fill(sum.begin(), sum.end(), Vec3::Zero());
      std::fill(at_edge.begin(), at_edge.end(), 0);
      int count = 0;
      topo.for_each_neighbour(r, [&](int u) {
        for (size_t m = 0; m < k_fields; ++m)
          if (slot[u] >= 0 && reaches[m][static_cast<size_t>(slot[u])]) sum[m] += own[m][static_cast<size_t>(slot[u])];
          else at_edge[m] = 1;
        ++count;
      });
      next_slot.push_back(s);
      for (size_t m = 0; m < k_fields; ++m) {
        const Vec3& d = own[m][static_cast<size_t>(s)];
        const double by = at_edge[m] ? damp.edge : damp.inside;
        next_value.push_back(m >= held && reaches[m][static_cast<size_t>(s)]
                                 ? Vec3(by * 0.5 * (d + (count ? Vec3(sum[m] / count) : d)))
                                 : d);
      }
    };
    // A sliver's apex follows the point of its long side beneath it: the
    // sliver turns over as soon as the apex crosses that side, however
    // little the skin moves, and evening out its corners flattened the
    // whole field around it (ICT 7008 decimated to a seventh: a cheek
    // sliver 28 % IOD long and 0.8 % high took the zygomatic major's pull
    // at the mouth corner down to a fifth, and the smile with it).
    auto follow = [&](int t) {
      if (round >= rounds) return false;
      int r[3];
      Vec3 p[3];
      for (int k = 0; k < 3; ++k) {
        r[k] = topo.representative[mesh.triangles(t, k)];
        p[k] = mesh.vertices.row(r[k]).transpose();
      }
      int apex = 0;  // the corner opposite the longest side
      double longest = 0;
      for (int k = 0; k < 3; ++k) {
        const double l = (p[(k + 1) % 3] - p[(k + 2) % 3]).squaredNorm();
        if (l > longest) longest = l, apex = k;
      }
      const int b = (apex + 1) % 3, c = (apex + 2) % 3;
      if (!((p[b] - p[apex]).cross(p[c] - p[apex]).norm() < kSliver * longest)) return false;
      const int sa = slot[r[apex]];
      if (sa < 0 || eased[static_cast<size_t>(sa)]) return sa >= 0;
      eased[static_cast<size_t>(sa)] = 1;
      const double along = std::clamp((p[apex] - p[b]).dot(p[c] - p[b]) / longest, 0.0, 1.0);
      next_slot.push_back(sa);
      for (size_t m = 0; m < k_fields; ++m) {
        auto at = [&](int q) { return slot[r[q]] >= 0 ? own[m][static_cast<size_t>(slot[r[q]])] : Vec3::Zero(); };
        next_value.push_back(m >= held && reaches[m][static_cast<size_t>(sa)] ? Vec3((1 - along) * at(b) + along * at(c))
                                                                             : own[m][static_cast<size_t>(sa)]);
      }
      return true;
    };
    for (int t : folds) {
      if (follow(t)) continue;
      for (int k = 0; k < 3; ++k) {
        const int r = topo.representative[mesh.triangles(t, k)];
        ease(r);
        if (damp.inside < 1) topo.for_each_neighbour(r, ease);
      }
    }
    for (size_t i = 0; i < next_slot.size(); ++i) {
      const size_t s = static_cast<size_t>(next_slot[i]);
      total[s] = Vec3::Zero();
      for (size_t m = 0; m < k_fields; ++m) total[s] += contractions[m] * (own[m][s] = next_value[i * k_fields + m]);
    }
    folds = folded();
    if (folds.size() < fewest) {
      fewest = folds.size();
      fewest_own = own;
    }
  }
  for (size_t m = 0; m < k_fields; ++m)
    for (size_t i = 0; i < fields[m]->vertices.size(); ++i)
      fields[m]->displacement[i] = fewest_own[m][static_cast<size_t>(slot[topo.representative[fields[m]->vertices[i]]])];
  return static_cast<int>(fewest);
}

int unfold_field(MuscleField& field, const Mesh& mesh, const Topology& topo, int rounds) {
  return unfold_fields({&field}, mesh, topo, rounds);
}

}  // namespace facerig
