#pragma once
// Differential geometry of the surface (paper section 1.1): vertex normals,
// how fast they change, and the discrete curvatures of Meyer, Desbrun,
// Schroeder and Barr (2002) over the mixed Voronoi area.
#include <Eigen/Core>

#include "facerig/mesh.hpp"
#include "facerig/topology.hpp"

namespace facerig {

struct SurfaceFields {
  Points normals;                 // V x 3, unit, area-weighted from incident triangles
  Eigen::VectorXd area;           // mixed Voronoi area (obtuse triangles: 1/2 and 1/4 rule)
  Eigen::VectorXd angle_deficit;  // 2*pi - sum of angles (pi - sum on boundaries)
  Eigen::VectorXd gaussian;       // K = angle_deficit / area
  Eigen::VectorXd mean;           // H, signed: > 0 where the surface is convex (bulges outwards)
  Eigen::VectorXd normal_rate;    // max over the one-ring of |n_i - n_j| / |x_i - x_j| (1 / length)
};

// Every field is indexed by vertex; welded copies carry their representative's
// values. Isolated vertices get zero curvature and a zero normal.
SurfaceFields compute_surface_fields(const Mesh& mesh, const Topology& topo);

// SurfaceFields::normals alone, the same to the last bit, at a tenth of the
// cost (the rig's noise test needs only them).
Points vertex_normals(const Mesh& mesh, const Topology& topo);

// The paper's mode for very uneven meshes: only the sign of K counts
// (-1, 0, +1), with |angle deficit| below `flat_angle` radians taken as 0.
Eigen::VectorXi gaussian_sign(const SurfaceFields& fields, double flat_angle);

// Histogram equalisation (paper fig. 6b): each value replaced by its rank
// quantile in [0, 1], so features stand out whatever the mesh's density.
Eigen::VectorXd equalize_histogram(const Eigen::VectorXd& values);

}  // namespace facerig
