#pragma once
// The muscles of a head and what each does to its skin at full contraction.
#include <vector>

#include "facerig/eyelids.hpp"
#include "facerig/face_muscles.hpp"
#include "facerig/jaw.hpp"
#include "facerig/mirror_landmarks.hpp"
#include "facerig/preset.hpp"

namespace facerig {

struct MuscleRig {
  FaceMuscles muscles;
  std::vector<MuscleField> fields;  // the linear muscles', then the sphincters', in FaceMuscles' order
  // The muscles each expression contracts, by their own names (sided), and
  // its jaw angle ("jaw", degrees, where it opens the jaw) and blinks
  // ("blink_L", "blink_R", where it blinks), that the fields were unfolded
  // for together (muscle_fields).
  std::vector<Preset> together;
};

// Places the muscles (place_face_muscles) and works out their fields over
// the skin vertices (`skin`: the head's largest part; teeth, eyeballs and
// other parts do not follow the muscles). With `mirror` (a skin that is its
// own mirror image across it) every right muscle is the mirror image of its
// left partner, ends and all. `expressions` (a presets table: any controls)
// are the ones the fields must pose without folds, with `lids` blinking and
// `jaw` turning the skin after them where they blink or open it; their
// controls that name muscles, the blinks and the jaw's become `together` (a
// name without a side for both sides).
// Throws InputError as place_face_muscles does.
MuscleRig build_muscle_rig(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                           const Landmarks& landmarks, const HeadFrame& frame, const ExactMirror* mirror = nullptr,
                           const std::vector<Preset>& expressions = {}, const JawRig* jaw = nullptr,
                           const EyelidRig* lids = nullptr);

// The fields of muscles already placed (read back from a rig file, edited by
// hand) over the skin vertices, in FaceMuscles' order, each unfolded
// (unfold_field): at full contraction no muscle on its own turns a triangle
// over; nor do muscles side by side that pull one way (the two levator
// labii of a side; zygomatic major and risorius) together, nor mirror
// partners whose fields meet, nor each set of muscles in `together` (sided
// names and contractions, as MuscleRig::together) contracted as it says:
// there the muscles it contracts most stay, the others give way
// (unfold_fields; all of them, where the ones it contracts most fold the
// skin among themselves), and each muscle so eased is again made to fold nothing
// alone. Where a set blinks ("blink_L", "blink_R" in `together`) and there
// are `lids`, they blink their skin after them (as blink_over), and where it
// opens the jaw ("jaw") and there is a `jaw`, it turns it after that, as
// evaluate poses them: a triangle those turn over on their own is theirs
// (mend_path, even_out_jaw_folds). Why the lids: ICT 7602's orbicularis
// oculi with a fifth of a blink (ARKit's eyeSquintRight) turned 2 triangles
// by the eye over that neither does alone.
std::vector<MuscleField> muscle_fields(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                                       const FaceMuscles& muscles, const std::vector<Preset>& together = {},
                                       const JawRig* jaw = nullptr, const EyelidRig* lids = nullptr);

}  // namespace facerig
