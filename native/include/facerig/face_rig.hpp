#pragma once
// The whole rig of a head: its muscles (paper 3.1-3.2), jaw (3.3), eyelids,
// and the separate parts that ride on the skin; and `evaluate`, which poses it.
#include <string>
#include <vector>

#include "facerig/denoise.hpp"
#include "facerig/eyelids.hpp"
#include "facerig/jaw.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/muscle_rig.hpp"

namespace facerig {

// Separate parts that sit on the skin (lashes, brow hair cards, a tear line
// not welded to the lids): each vertex moves as its nearest skin vertex does.
struct Followers {
  std::vector<int> vertices, anchors;  // anchors[i]: the skin vertex vertices[i] follows
};

struct RigOptions {
  JawOptions jaw;
  EyelidOptions eyelids;
  // A noisy surface has its eye openings found on a copy smoothed this many
  // rounds (build_eyelids): those its detection smoothed it by
  // (Detection::smoothing_rounds), or, below 0, as many as the detector's
  // defaults would (the rig measures the noise itself then).
  int smoothing_rounds = -1;
  // A part follows the skin when every vertex of it lies within this many
  // median skin edges of the skin (lashes touch it; teeth and eyeballs do not).
  double follow_edges = 2.0;
  // The expressions (a presets table) the muscles are made to pose without
  // turning a triangle over, each one's muscles together (muscle_fields);
  // the rig keeps them (MuscleRig::together) and its file too. Empty: each
  // muscle on its own, the named pairs and the mirror partners only.
  std::vector<Preset> expressions;
  // Rounds of evening out the lids' holds where one of those expressions
  // with a full blink on top turns a triangle over (even_out_holds).
  int hold_rounds = 20;
};

struct FaceRig {
  int vertex_count = 0;  // of the mesh it was built for
  // The landmarks the rig was placed from: the detected ones, mirror-averaged
  // on an exactly symmetric skin, and the missing ones estimated (found, reason "estimated").
  Landmarks landmarks;
  HeadFrame frame;
  MuscleRig muscles;
  JawRig jaw;
  EyelidRig eyelids;
  Followers followers;
  // Landmarks that had to be estimated and other things a user should know.
  std::vector<std::string> notes;

  // The muscles' names in field order (the order of Pose::contractions).
  std::vector<std::string> muscle_names() const;
  // Position of a muscle in that order, or -1 for a name that is not one.
  int muscle_index(const std::string& name) const;
};

// Everything from the landmarks: the skin is the largest part. Throws
// InputError when the eye or mouth corners are missing.
FaceRig build_face_rig(const Mesh& mesh, const Landmarks& landmarks, const HeadFrame& frame,
                       const RigOptions& options = {});
// The rig of a detected head: its landmarks, frame and smoothing rounds.
FaceRig build_face_rig(const Mesh& mesh, const Detection& detection, RigOptions options = {});

// Separate parts, other than `still` ones, that lie on the skin.
Followers find_followers(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                         const std::vector<char>& still_part, double max_distance);

struct Pose {
  std::vector<double> contractions;  // one per muscle in FaceRig order (missing ones are 0)
  double jaw = 0;                    // radians; positive opens
  double blink_L = 0, blink_R = 0;   // 0 open as modelled, 1 closed
};

// The posed vertices: rest + the muscles' fields, then the lids turned, then
// the jaw turned, then the followers moved with their anchors. Touches only
// the vertices some control reaches; deterministic.
Points evaluate(const FaceRig& rig, const Points& rest, const Pose& pose);

}  // namespace facerig
