#pragma once
// The mirror plane of a (nearly) bilaterally symmetric surface.
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

struct MirrorPlane {
  Vec3 point = Vec3::Zero();   // a point on the plane
  Vec3 normal = Vec3::UnitX(); // unit; its sign is arbitrary
  double error = 0;            // mean distance of a mirrored sample to the surface, / RMS radius
};

// points: the surface's vertices (or a dense sample of them). Scores a sphere of
// candidate normals by how well the mirrored samples land on the samples,
// then refines the best few by iterating mirror-pair correspondences (an ICP
// on the plane). Works for any position, scale and orientation.
MirrorPlane find_mirror_plane(const std::vector<Vec3>& points);

}  // namespace facerig
