#pragma once
// Reading OBJ files (with their MTL materials and texture names) into a Mesh.
#include <string>

#include "facerig/mesh.hpp"

namespace facerig {

// Reads path with OpenMesh. Polygons become triangle fans; per-corner UVs are
// kept when the file has them; each triangle's material points at the image of
// its MTL material (map_Kd, resolved relative to the OBJ's folder).
// Vertex indices match the file's `v` lines: OpenMesh duplicates the corners
// of faces it cannot attach (non-manifold input); those are mapped back to the
// file's vertex at the same position, so nothing the user wrote is renumbered.
// Throws InputError when the file is missing or unreadable.
Mesh read_obj(const std::string& path);

}  // namespace facerig
