// libFuzzer target: rig construction from raw arrays and landmark positions
// (as build_rig gets them from Python: a validated mesh, a detection's
// landmarks and frame), then one pose evaluated. InputError is the clean
// refusal; anything else crashes the run.
#include <cstdio>
#include <cstdlib>

#include "fuzz_arrays.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facerig;
  fuzz::Bytes in(data, size);
  const Mesh mesh = fuzz::decode_mesh(in);
  const fuzz::RigInputs inputs = fuzz::decode_rig_inputs(in, mesh);
  try {
    validate(mesh);
    const FaceRig rig = build_face_rig(mesh, inputs.landmarks, inputs.frame);
    const Pose pose = fuzz::decode_pose(in, rig.muscles.fields.size());
    const Points posed = evaluate(rig, mesh.vertices, pose);
    if (posed.rows() != mesh.vertices.rows()) {
      std::fprintf(stderr, "fuzz_rig: evaluate returned %ld rows for %ld vertices\n", static_cast<long>(posed.rows()),
                   static_cast<long>(mesh.vertices.rows()));
      std::abort();
    }
  } catch (const InputError&) {
  }
  return 0;
}
