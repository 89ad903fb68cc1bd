// libFuzzer target: the OBJ/MTL reader on arbitrary bytes. The input is the
// OBJ text, then optionally a NUL byte and the MTL text, which is written
// next to it as fuzz.mtl (the seeds say "mtllib fuzz.mtl"). read_obj only
// takes a path (OpenMesh opens the MTL relative to the OBJ), so both go to a
// scratch folder of this process.
//
// InputError (missing or unreadable file) is the clean refusal. A mesh that
// breaks what read_obj promises (indices into the file's vertices, one UV per
// corner, materials that exist) is a bug, as is anything that crashes.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "facerig/obj_reader.hpp"

namespace {

namespace fs = std::filesystem;

// The scratch folder, removed when the fuzzer exits normally.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("facerig_fuzz_obj_" + std::to_string(getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

void write(const fs::path& p, const uint8_t* data, size_t size) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_obj_reader: read_obj returned a mesh with %s\n", what);
  std::abort();
}

// What read_obj promises of the mesh it returns (obj_reader.hpp).
void check(const facerig::Mesh& m) {
  const auto v = m.vertices.rows(), t = m.triangles.rows();
  if (t > 0 && (m.triangles.minCoeff() < 0 || m.triangles.maxCoeff() >= v)) broken("a vertex index out of range");
  if (m.corner_uvs.rows() != 0 && m.corner_uvs.rows() != 3 * t) broken("corner UVs that are not 3 per triangle");
  if (!m.triangle_material.empty() && m.triangle_material.size() != static_cast<size_t>(t))
    broken("triangle materials that are not one per triangle");
  for (int k : m.triangle_material)
    if (k < -1 || k >= static_cast<int>(m.materials.size())) broken("a triangle material that does not exist");
  if (m.vertex_colours.rows() != 0 && m.vertex_colours.rows() != v) broken("vertex colours not one per vertex");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const Scratch scratch;
  const fs::path obj = scratch.dir / "fuzz.obj", mtl = scratch.dir / "fuzz.mtl";
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t obj_size = nul ? static_cast<size_t>(nul - data) : size;
  write(obj, data, obj_size);
  // Without an MTL chunk there is no MTL file (not the previous input's).
  std::error_code ec;
  if (nul) write(mtl, nul + 1, size - obj_size - 1);
  else fs::remove(mtl, ec);
  try {
    const facerig::Mesh mesh = facerig::read_obj(obj.string());
    check(mesh);
    facerig::validate(mesh);
  } catch (const facerig::InputError&) {
  }
  return 0;
}
