#pragma once
// Points spread evenly over a surface by area, so coarse stages see the same
// shape whatever the mesh's vertex density (a 468-vertex mask, a 1M scan).
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

// About `count` points on the triangles whose first corner has mask != 0,
// each triangle getting a share proportional to its area (deterministic:
// stratified barycentric points, the remainder carried to the next triangle
// in the file's order, or along a Morton curve for meshes much finer than
// the points). winding, when given (Topology::winding), leaves out the
// triangles it marks 0 and lays flipped ones out as if unflipped.
std::vector<Vec3> sample_surface(const Mesh& mesh, const std::vector<char>& mask, int count,
                                 const std::vector<signed char>* winding = nullptr);

}  // namespace facerig
