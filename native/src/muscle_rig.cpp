#include "facerig/muscle_rig.hpp"

namespace facerig {

MuscleRig build_muscle_rig(const Mesh& mesh, const std::vector<char>& skin, const Landmarks& landmarks,
                           const HeadFrame& frame) {
  MuscleRig rig;
  rig.muscles = place_face_muscles(landmarks, frame);
  for (const LinearMuscle& m : rig.muscles.linear) rig.fields.push_back(linear_field(m, mesh.vertices, &skin));
  for (const SphincterMuscle& m : rig.muscles.sphincters) rig.fields.push_back(sphincter_field(m, mesh.vertices, &skin));
  return rig;
}

}  // namespace facerig
