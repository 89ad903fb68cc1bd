#pragma once
// Writing a posed head back as OBJ.
#include <string>

#include "facerig/mesh.hpp"

namespace facerig {

// Copies the OBJ file `source` to `target` with its vertex positions ("v"
// lines, in order: read_obj keeps the file's vertex order) replaced by
// `positions`; everything else (UVs, normals, faces, groups, materials,
// vertex colours) is kept. Written to another folder, it gets its own copy of
// the materials (TARGET_STEM.mtl beside it, image paths re-pointed) so it
// still finds its textures. Throws InputError when a file cannot be read or
// written or the vertex counts differ.
void write_obj_with_positions(const std::string& source, const Points& positions, const std::string& target);

}  // namespace facerig
