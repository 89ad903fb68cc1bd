#pragma once
// The rig as a JSON file (facerig rig -o RIG.json): landmarks, frame, every
// muscle with its parameters, the jaw's axis and weights, the eyelids'
// pivots and turns, the followers. Muscle fields are not stored: they follow
// from the parameters and the mesh, so a hand-edited muscle takes effect.
#include <string>

#include "facerig/face_rig.hpp"

namespace facerig {

std::string rig_to_json(const FaceRig& rig);

// The rig for `mesh` (the mesh it was built on: same vertex count) from
// rig_to_json's text, with the muscle fields worked out again. Throws
// InputError on text that is not a rig file or belongs to another mesh.
FaceRig rig_from_json(const std::string& text, const Mesh& mesh);

}  // namespace facerig
