#include "facerig/unfold_field.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace facerig {
namespace {

// Each round takes a folding corner part of the way to its neighbours'
// mean and moves it a little less: averaging alone evens out a spike, but
// leaves a field that changes at an even rate as it is, and such a field
// still folds a triangle lying steeply across it (inside the upper lip:
// ICT 7009's levator labii superioris, when its cone was 20 degrees).
constexpr double kDamping = 0.8;

}  // namespace

int unfold_field(MuscleField& field, const Mesh& mesh, const Topology& topo, int rounds) {
  // Displacement by representative (copies of one position share it), in
  // slots: slot[r] is r's place in reps and moved, -1 off the field.
  std::vector<int> slot(static_cast<size_t>(topo.vertex_count()), -1), reps;
  std::vector<Vec3> moved;
  for (size_t i = 0; i < field.vertices.size(); ++i) {
    const int r = topo.representative[field.vertices[i]];
    if (slot[r] >= 0) continue;
    slot[r] = static_cast<int>(reps.size());
    reps.push_back(r);
    moved.push_back(field.displacement[i]);
  }
  std::vector<int> reached;  // triangles with a corner in the field, each once
  std::vector<char> listed(static_cast<size_t>(mesh.triangles.rows()), 0);
  for (int r : reps)
    for (int k = topo.face_offsets[r]; k < topo.face_offsets[r + 1]; ++k)
      if (!listed[topo.faces[k]]) {
        listed[topo.faces[k]] = 1;
        reached.push_back(topo.faces[k]);
      }
  auto corner = [&](int t, int k, bool posed) {
    const int v = mesh.triangles(t, k);
    Vec3 p = mesh.vertices.row(v).transpose();
    const int s = slot[topo.representative[v]];
    if (posed && s >= 0) p += moved[static_cast<size_t>(s)];
    return p;
  };
  auto normal = [&](int t, bool posed) {
    const Vec3 a = corner(t, 0, posed);
    return Vec3((corner(t, 1, posed) - a).cross(corner(t, 2, posed) - a));
  };
  std::vector<Vec3> before(reached.size());
  for (size_t i = 0; i < reached.size(); ++i) before[i] = normal(reached[i], false);
  auto folded = [&] {
    std::vector<int> out;
    for (size_t i = 0; i < reached.size(); ++i)
      if (before[i].squaredNorm() > 0 && before[i].dot(normal(reached[i], true)) <= 0) out.push_back(reached[i]);
    return out;
  };
  std::vector<int> folds = folded();
  // Evened out first; damped (with the ring round each corner, so the dip
  // has no step at its edge) only where that leaves folds.
  std::vector<char> eased(reps.size());
  for (int round = 0; round < 2 * rounds && !folds.empty(); ++round) {
    const double damp = round >= rounds ? kDamping : 1.0;
    std::vector<std::pair<int, Vec3>> next;
    std::fill(eased.begin(), eased.end(), 0);
    auto ease = [&](int r) {
      const int s = slot[r];
      if (s < 0 || eased[s]) return;
      eased[s] = 1;
      Vec3 sum = Vec3::Zero();
      int n = 0;
      topo.for_each_neighbour(r, [&](int u) {
        if (slot[u] >= 0) sum += moved[static_cast<size_t>(slot[u])];
        ++n;
      });
      const Vec3& own = moved[static_cast<size_t>(s)];
      next.emplace_back(s, damp * 0.5 * (own + (n ? Vec3(sum / n) : own)));
    };
    for (int t : folds)
      for (int k = 0; k < 3; ++k) {
        const int r = topo.representative[mesh.triangles(t, k)];
        ease(r);
        if (damp < 1) topo.for_each_neighbour(r, ease);
      }
    for (const auto& [s, d] : next) moved[static_cast<size_t>(s)] = d;
    folds = folded();
  }
  for (size_t i = 0; i < field.vertices.size(); ++i)
    field.displacement[i] = moved[static_cast<size_t>(slot[topo.representative[field.vertices[i]]])];
  return static_cast<int>(folds.size());
}

}  // namespace facerig
