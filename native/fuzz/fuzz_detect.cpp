// libFuzzer target: landmark detection from raw arrays, as the bindings call
// it (vertices, triangles, optional vertex colours, optional up/front hints).
// An InputError is the documented, clean refusal of a mesh that is not a
// usable head; anything else (another exception, a sanitizer report, a
// landmark that does not belong to the mesh) is a bug and crashes the run.
#include <cstdlib>
#include <cstdio>

#include "fuzz_arrays.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace facerig;
  fuzz::Bytes in(data, size);
  const Mesh mesh = fuzz::decode_mesh(in);
  const DetectOptions options = fuzz::decode_detect_options(in);
  try {
    const Detection d = detect_landmarks(mesh, options);
    // What detect_landmarks promises of a result: found landmarks are vertices of the mesh.
    for (const LandmarkPoint& p : d.landmarks.points)
      if (p.found && (p.vertex < 0 || p.vertex >= mesh.vertices.rows() || !p.position.allFinite())) {
        std::fprintf(stderr, "fuzz_detect: a found landmark at vertex %d of %ld\n", p.vertex,
                     static_cast<long>(mesh.vertices.rows()));
        std::abort();
      }
  } catch (const InputError&) {
  }
  return 0;
}
