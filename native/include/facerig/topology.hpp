#pragma once
// Who touches whom: welded vertices, one-ring neighbours, incident triangles,
// open boundaries and connected parts. Kept as flat arrays (CSR) rather than
// a halfedge mesh because studio meshes are often non-manifold, which a
// halfedge structure cannot hold without splitting the user's vertices.
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

struct Topology {
  // Coincident vertices (UV seams, duplicates) are welded: each vertex points
  // to the representative that stands for all copies at its position.
  std::vector<int> representative;
  // One-ring of each representative: ring[ring_offsets[v] .. ring_offsets[v+1]).
  std::vector<int> ring_offsets, ring;
  // Triangles around each representative, same layout.
  std::vector<int> face_offsets, faces;
  // Representative lies on an open boundary or a non-manifold edge.
  std::vector<char> boundary;
  // Connected part of every vertex (copies share their representative's part).
  std::vector<int> part;
  int part_count = 0;
  // Per triangle: +1 wound as stored, -1 wound the other way from its
  // neighbours (each orientable patch keeps the winding most of its
  // triangles have), 0 left out of rings, faces and curvature: a corner
  // repeats after welding, it has no area, or it repeats an earlier
  // triangle's corners. Files with flipped or doubled faces then give the
  // surface they show.
  std::vector<signed char> winding;

  int vertex_count() const { return static_cast<int>(representative.size()); }
  template <class F> void for_each_neighbour(int v, F&& f) const {
    for (int k = ring_offsets[v]; k < ring_offsets[v + 1]; ++k) f(ring[k]);
  }
};

// weld_tolerance: vertices closer than this (in mesh units) become one.
Topology build_topology(const Mesh& mesh, double weld_tolerance);

// The triangle's corners after welding.
Eigen::Vector3i welded_triangle(const Mesh& mesh, const Topology& topo, Eigen::Index t);

// Surface area of each part (index = part id).
std::vector<double> part_areas(const Mesh& mesh, const Topology& topo);

// Per part: 1 when the part has no open boundary (an eyeball, a tooth).
std::vector<char> closed_parts(const Topology& topo);

// The representatives (one vertex per welded position) of the masked
// vertices, in index order.
std::vector<int> representatives(const Topology& topo, const std::vector<char>& mask);

// Median length of the edges between the masked representatives (0 when
// there are none): the mesh's own scale for "a few edges", so that blends and
// gaps never get narrower than the triangles they cross.
double median_edge_length(const Mesh& mesh, const Topology& topo, const std::vector<char>& mask);

// Connected parts as the triangles index them, nothing welded (a model's own
// pieces: lashes or shells snapped onto the skin stay apart); part id per
// vertex, ids 0 .. count-1, in order of first vertex.
std::vector<int> unwelded_parts(const Mesh& mesh, int* count = nullptr);

// A tolerance that welds only what is really coincident, for any scale (of
// the vertices the triangles use: a stray loose vertex does not count).
double default_weld_tolerance(const Mesh& mesh);

}  // namespace facerig
