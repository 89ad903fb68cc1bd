#pragma once
// Points spread evenly over a surface by area, so coarse stages see the same
// shape whatever the mesh's vertex density (a 468-vertex mask, a 1M scan).
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

// About `count` points on the triangles whose first corner has mask != 0,
// each triangle getting a share proportional to its area (deterministic:
// stratified barycentric points, each share rounded by a fixed hash of the
// triangle's corner indices, so the points do not depend on the order or
// winding of the triangles). welded, when given (Topology::representative),
// names each corner by its welded vertex, so copies of a vertex count as one.
std::vector<Vec3> sample_surface(const Mesh& mesh, const std::vector<char>& mask, int count,
                                 const std::vector<int>* welded = nullptr);

}  // namespace facerig
