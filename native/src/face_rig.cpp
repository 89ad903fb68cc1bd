#include "facerig/face_rig.hpp"

#include <cmath>

#include "facerig/estimated_brows.hpp"
#include "facerig/estimated_lips.hpp"
#include "facerig/even_out.hpp"
#include "facerig/geometry.hpp"
#include "facerig/mirror_landmarks.hpp"
#include "facerig/presets.hpp"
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
// turns over or the rounds run out, keeping the round with the fewest
// (even_out_folds, both lids at once).
// Why: below the lower lid towards the nose the levators pull the skin up
// 1-5 % IOD in disgust, and the hold fading there (0.2-0.5 across a
// triangle) folded 1-5 triangles with a blink on 22 of 192 ICT heads
// (surprise, fear or sadness 1-2 on 9 more); evened out, none.
void even_out_holds(FaceRig& rig, const Mesh& mesh, const Topology& topo, int rounds) {
  // Both lids' holds by representative (0 where none: the lids lie far apart).
  std::vector<double> hold(static_cast<size_t>(topo.vertex_count()), 0.0);
  std::vector<char> held(static_cast<size_t>(topo.vertex_count()), 0), fixed(static_cast<size_t>(topo.vertex_count()), 1);
  std::vector<Eyelid*> lids;
  for (Eyelid* lid : {&rig.eyelids.left, &rig.eyelids.right}) {
    if (lid->hold_vertices.empty()) continue;
    lids.push_back(lid);
    for (size_t i = 0; i < lid->hold_vertices.size(); ++i) {
      const int r = topo.representative[lid->hold_vertices[i]];
      hold[r] = lid->hold[i];
      held[r] = 1;
      fixed[r] = 0;
    }
    for (const auto* rim : {&lid->upper_rim, &lid->lower_rim})
      for (int v : *rim) fixed[topo.representative[v]] = 1;
  }
  if (lids.empty()) return;
  std::vector<Eigen::Index> near;  // triangles with a held corner
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (held[topo.representative[mesh.triangles(t, k)]]) {
        near.push_back(t);
        break;
      }
  // Each expression's muscles with both eyes shut; only those that pull
  // some held skin can fold it.
  std::vector<Pose> poses;
  for (const Preset& p : rig.muscles.together) {
    Pose pose = preset_pose(rig, p);
    pose.blink_L = pose.blink_R = 1;
    bool pulls = false;
    for (size_t k = 0; k < pose.contractions.size(); ++k)
      if (pose.contractions[k] != 0)
        for (int v : rig.muscles.fields[k].vertices) pulls |= held[topo.representative[v]] != 0;
    if (pulls) poses.push_back(std::move(pose));
  }
  auto store = [&](const std::vector<double>& values) {
    for (Eyelid* lid : lids)
      for (size_t i = 0; i < lid->hold_vertices.size(); ++i) lid->hold[i] = values[topo.representative[lid->hold_vertices[i]]];
  };
  auto folded = [&](const std::vector<double>& values) {
    store(values);
    std::vector<Eigen::Index> out;
    for (const Pose& pose : poses) {
      const Points x = evaluate(rig, mesh.vertices, pose);
      for (Eigen::Index t : near)
        if (turned_over(mesh, x, t)) out.push_back(t);
    }
    return out;
  };
  store(even_out_folds(
            hold, mesh, topo, [&](int r) { return fixed[r] != 0; }, [](int) { return false; }, folded, rounds)
            .first);
}

}  // namespace

FaceRig build_face_rig(const Mesh& mesh, const Landmarks& landmarks, const HeadFrame& frame, const RigOptions& o) {
  FaceRig rig;
  rig.vertex_count = static_cast<int>(mesh.vertices.rows());
  const Topology topo = build_topology(mesh, default_weld_tolerance(mesh));
  const std::vector<char> skin = skin_of_frame(mesh, topo, frame);
  const double edge = median_edge_length(mesh, topo, skin);
  const ExactMirror mirror = exact_mirror(mesh, topo, skin, frame, edge);
  const Landmarks eyes_whole = with_eye_corners(landmarks, frame, rig.notes);
  const Landmarks shaped = with_estimated_lips(mesh, skin, with_estimated_brows(mesh, skin, eyes_whole, frame, rig.notes),
                                               frame, rig.notes);
  const Landmarks used = mirror.found ? mirror_averaged(shaped, mirror) : shaped;
  rig.frame = mirror.found ? mirrored_frame(frame, mirror) : frame;
  if (mirror.found)
    rig.notes.push_back("the skin is mirror-symmetric: landmark pairs averaged with their mirror images, the frame "
                        "put on the mirror plane");
  // (the jaw and the lids first: they move the muscles' skin after them
  // where an expression opens the jaw or blinks)
  rig.jaw = build_jaw(mesh, topo, skin, used, rig.frame, o.jaw, edge);
  const int rounds = o.smoothing_rounds >= 0
                         ? o.smoothing_rounds
                         : smoothing_rounds(bending_correlation(mesh, topo, vertex_normals(mesh, topo)), NoiseOptions{});
  const Points smoothed = rounds > 0 ? taubin_smoothed(mesh, topo, rounds) : Points();
  rig.eyelids = build_eyelids(mesh, topo, skin, used, rig.frame, o.eyelids, mirror.found ? &mirror : nullptr,
                              rounds > 0 ? &smoothed : nullptr);
  rig.muscles = build_muscle_rig(mesh, topo, skin, used, rig.frame, mirror.found ? &mirror : nullptr, o.expressions,
                                 &rig.jaw, &rig.eyelids);
  rig.landmarks = rig.muscles.muscles.placed;
  for (const auto& [k, h] : {std::pair{Landmark::jaw_hinge_L, rig.jaw.hinge_L}, std::pair{Landmark::jaw_hinge_R, rig.jaw.hinge_R}})
    if (!rig.landmarks[k].found) rig.landmarks[k] = estimated_at(h);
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
