#include "facerig/face_rig.hpp"

#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "facerig/geometry.hpp"
#include "facerig/mirror_landmarks.hpp"
#include "facerig/spatial_grid.hpp"

namespace facerig {

std::vector<std::string> FaceRig::muscle_names() const {
  std::vector<std::string> names;
  for (const MuscleField& f : muscles.fields) names.push_back(f.name);
  return names;
}

int FaceRig::muscle_index(const std::string& name) const {
  for (size_t i = 0; i < muscles.fields.size(); ++i)
    if (muscles.fields[i].name == name) return static_cast<int>(i);
  return -1;
}

Followers find_followers(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                         const std::vector<char>& still_part, double max_distance) {
  Followers out;
  if (!(max_distance > 0)) return out;
  const std::vector<int> skin_index = representatives(topo, skin);
  if (skin_index.empty()) return out;
  const SpatialGrid grid(positions(mesh, skin_index), max_distance);
  // A part follows only when all of it is near the skin: each vertex's
  // nearest skin vertex, and per part whether every vertex had one.
  std::vector<int> anchor(static_cast<size_t>(topo.vertex_count()), -1);
  std::vector<char> near(static_cast<size_t>(topo.part_count), 1);
  for (int v = 0; v < topo.vertex_count(); ++v) {
    const int p = topo.part[v];
    if (skin[v] || still_part[p] || !near[p]) continue;
    const int k = grid.nearest(mesh.vertices.row(v).transpose(), max_distance);
    if (k < 0) near[p] = 0;
    else anchor[v] = skin_index[static_cast<size_t>(k)];
  }
  for (int v = 0; v < topo.vertex_count(); ++v)
    if (anchor[v] >= 0 && near[topo.part[v]]) {
      out.vertices.push_back(v);
      out.anchors.push_back(anchor[v]);
    }
  return out;
}

namespace {

// Where an expression the rig is built for (MuscleRig::together) with a
// full blink on top still turns a triangle of a lid's holds over, the holds
// of its corners take their mean (a corner without a hold counts as none
// and stays so; the rims' stay whole): again, ring by ring, until none
// turns over or the rounds run out, keeping the round with the fewest.
// Why: below the lower lid towards the nose the levators pull the skin up
// 1-5 % IOD in disgust, and the hold fading there (0.2-0.5 across a
// triangle) folded 1-5 triangles with a blink on 22 of 192 ICT heads
// (surprise, fear or sadness 1-2 on 9 more); evened out, none.
void even_out_holds(FaceRig& rig, const Mesh& mesh, const Topology& topo, int rounds) {
  struct Holds {
    Eyelid* lid;
    std::unordered_map<int, size_t> slot;  // representative: index in hold
    std::unordered_set<int> rim;
    std::vector<Eigen::Index> near;        // triangles with a held corner
    std::vector<Eigen::Index> folds;
    std::vector<double> best;
    size_t fewest = 0;
  };
  std::vector<Holds> lids;
  std::vector<char> held(static_cast<size_t>(topo.vertex_count()), 0);  // by representative
  for (Eyelid* lid : {&rig.eyelids.left, &rig.eyelids.right}) {
    if (lid->hold_vertices.empty()) continue;
    Holds h{lid, {}, {}, {}, {}, lid->hold, 0};
    std::vector<char> own(static_cast<size_t>(topo.vertex_count()), 0);  // by representative
    for (size_t i = 0; i < lid->hold_vertices.size(); ++i) {
      const int r = topo.representative[lid->hold_vertices[i]];
      h.slot.emplace(r, i);
      held[r] = own[r] = 1;
    }
    for (const auto* r : {&lid->upper_rim, &lid->lower_rim})
      for (int v : *r) h.rim.insert(topo.representative[v]);
    for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
      for (int k = 0; k < 3; ++k)
        if (own[topo.representative[mesh.triangles(t, k)]]) {
          h.near.push_back(t);
          break;
        }
    lids.push_back(std::move(h));
  }
  if (lids.empty()) return;
  // Each expression's muscles with both eyes shut; only those that pull
  // some held skin can fold it.
  std::vector<Pose> poses;
  for (const Preset& p : rig.muscles.together) {
    Pose pose;
    pose.contractions.assign(rig.muscles.fields.size(), 0.0);
    bool pulls = false;
    for (const auto& [name, value] : p.controls)
      if (const int k = rig.muscle_index(name); k >= 0) {
        pose.contractions[static_cast<size_t>(k)] += value;
        for (int v : rig.muscles.fields[static_cast<size_t>(k)].vertices) pulls |= held[topo.representative[v]] != 0;
      }
    pose.blink_L = pose.blink_R = 1;
    if (pulls) poses.push_back(std::move(pose));
  }
  auto find_folds = [&] {
    for (Holds& h : lids) h.folds.clear();
    for (const Pose& pose : poses) {
      const Points x = evaluate(rig, mesh.vertices, pose);
      for (Holds& h : lids)
        for (Eigen::Index t : h.near)
          if (turned_over(mesh, x, t)) h.folds.push_back(t);
    }
  };
  find_folds();
  for (Holds& h : lids) h.fewest = h.folds.size();
  for (int round = 0; round < rounds; ++round) {
    bool any = false;
    for (Holds& h : lids) {
      if (h.folds.empty()) continue;
      any = true;
      std::vector<double>& hold = h.lid->hold;
      std::unordered_map<size_t, std::pair<double, int>> asks;
      for (Eigen::Index t : h.folds) {
        double mean = 0;
        for (int k = 0; k < 3; ++k) {
          const auto it = h.slot.find(topo.representative[mesh.triangles(t, k)]);
          mean += it == h.slot.end() ? 0.0 : hold[it->second] / 3;
        }
        for (int k = 0; k < 3; ++k) {
          const int r = topo.representative[mesh.triangles(t, k)];
          const auto it = h.slot.find(r);
          if (it == h.slot.end() || h.rim.count(r)) continue;
          auto& a = asks[it->second];
          a.first += mean;
          ++a.second;
        }
      }
      for (const auto& [i, a] : asks) hold[i] = a.first / a.second;
      // (copies share their representative's hold)
      for (size_t i = 0; i < h.lid->hold_vertices.size(); ++i)
        hold[i] = hold[h.slot.at(topo.representative[h.lid->hold_vertices[i]])];
    }
    if (!any) break;
    find_folds();
    for (Holds& h : lids)
      if (h.folds.size() < h.fewest) h.fewest = h.folds.size(), h.best = h.lid->hold;
  }
  for (Holds& h : lids) h.lid->hold = h.best;
}

}  // namespace

FaceRig build_face_rig(const Mesh& mesh, const Landmarks& landmarks, const HeadFrame& frame, const RigOptions& o) {
  FaceRig rig;
  rig.vertex_count = static_cast<int>(mesh.vertices.rows());
  const Topology topo = build_topology(mesh, default_weld_tolerance(mesh));
  const std::vector<char> skin = skin_of_frame(mesh, topo, frame);
  const double edge = median_edge_length(mesh, topo, skin);
  const ExactMirror mirror = exact_mirror(mesh, topo, skin, frame, edge);
  const Landmarks used = mirror.found ? mirror_averaged(landmarks, mirror) : landmarks;
  rig.frame = mirror.found ? mirrored_frame(frame, mirror) : frame;
  if (mirror.found)
    rig.notes.push_back("the skin is mirror-symmetric: landmark pairs averaged with their mirror images, the frame "
                        "put on the mirror plane");
  rig.muscles = build_muscle_rig(mesh, topo, skin, used, rig.frame, mirror.found ? &mirror : nullptr, o.expressions);
  rig.jaw = build_jaw(mesh, topo, skin, used, rig.frame, o.jaw);
  const int rounds = o.smoothing_rounds >= 0
                         ? o.smoothing_rounds
                         : smoothing_rounds(bending_correlation(mesh, topo, vertex_normals(mesh, topo)), NoiseOptions{});
  const Points smoothed = rounds > 0 ? taubin_smoothed(mesh, topo, rounds) : Points();
  rig.eyelids = build_eyelids(mesh, topo, skin, used, rig.frame, o.eyelids, mirror.found ? &mirror : nullptr,
                              rounds > 0 ? &smoothed : nullptr);
  rig.landmarks = rig.muscles.muscles.placed;
  for (const auto& [k, h] : {std::pair{Landmark::jaw_hinge_L, rig.jaw.hinge_L}, std::pair{Landmark::jaw_hinge_R, rig.jaw.hinge_R}})
    if (!rig.landmarks[k].found) {
      rig.landmarks[k].found = true;
      rig.landmarks[k].position = h;
      rig.landmarks[k].reason = "estimated";
    }
  // Eyeballs stay, and the jaw's rigid parts already move with it.
  std::vector<char> still(static_cast<size_t>(topo.part_count), 0);
  for (const Eyelid* lid : {&rig.eyelids.left, &rig.eyelids.right})
    for (int p : lid->eyeball_parts) still[static_cast<size_t>(p)] = 1;
  for (int v : rig.jaw.vertices)
    if (!skin[v]) still[static_cast<size_t>(topo.part[v])] = 1;
  rig.followers = find_followers(mesh, topo, skin, still, o.follow_edges * edge);
  even_out_holds(rig, mesh, topo, o.hold_rounds);
  for (const auto* list : {&rig.muscles.muscles.estimated, &rig.jaw.estimated}) {
    for (const std::string& e : *list) {
      bool known = false;
      for (const std::string& n : rig.notes) known |= n == e;
      if (!known) rig.notes.push_back(e);
    }
  }
  for (const auto& [lid, side] : {std::pair{&rig.eyelids.left, "left eye: "}, std::pair{&rig.eyelids.right, "right eye: "}})
    if (!lid->note.empty()) rig.notes.push_back(side + lid->note);
  return rig;
}

FaceRig build_face_rig(const Mesh& mesh, const Detection& d, RigOptions o) {
  o.smoothing_rounds = d.smoothing_rounds;
  return build_face_rig(mesh, d.landmarks, d.analysis.frame, o);
}

Points evaluate(const FaceRig& rig, const Points& rest, const Pose& pose) {
  if (rest.rows() != rig.vertex_count)
    throw InputError("evaluate: the rig was built for " + std::to_string(rig.vertex_count) + " vertices, not " +
                     std::to_string(rest.rows()));
  for (double b : {pose.jaw, pose.blink_L, pose.blink_R})
    if (!std::isfinite(b)) throw InputError("evaluate: the jaw angle and blinks must be finite");
  Points x = rest;
  add_fields(x, rig.muscles.fields, pose.contractions);
  blink_over(x, rest, rig.eyelids.left, pose.blink_L);
  blink_over(x, rest, rig.eyelids.right, pose.blink_R);
  turn_jaw(x, rig.jaw, pose.jaw);
  for (size_t i = 0; i < rig.followers.vertices.size(); ++i) {
    const int v = rig.followers.vertices[i], a = rig.followers.anchors[i];
    x.row(v) = rest.row(v) + (x.row(a) - rest.row(a));
  }
  return x;
}

}  // namespace facerig
