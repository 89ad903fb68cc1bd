#pragma once
// Which vertices a distant viewer sees: a depth buffer over the triangles of
// the occluding vertices (a triangle occludes when its first corner does).
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

// view: unit direction from the surface towards the viewer; up: any vector
// not parallel to it. pixel: depth-buffer cell size in mesh units (larger
// when the occluders would need more than 1024 cells a side: memory and
// time stay bounded on any mesh).
// tolerance: how far behind the visible depth a vertex may lie and still
// count as seen (covers the buffer's discretisation). occluders: per-vertex
// mask, or null for every triangle.
std::vector<char> visible_along(const Mesh& mesh, const Vec3& view, const Vec3& up, double pixel,
                                double tolerance, const std::vector<char>* occluders = nullptr);

}  // namespace facerig
