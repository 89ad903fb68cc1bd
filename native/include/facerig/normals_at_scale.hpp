#pragma once
// The surface's normal seen at a scale larger than its triangles.
#include <array>
#include <vector>

#include "facerig/mesh.hpp"
#include "facerig/topology.hpp"

namespace facerig {

// normal(v) for any vertex v: the surface's normal around v, over about
// `radius`: the normals of the triangles with a corner in `over`, each as
// large as the triangle (so the mesh's density does not weigh), averaged
// with weights fading smoothly to nothing at about that distance (a
// Gaussian of sigma about radius / 2), normalised; zero where that mean is
// zero or v lies farther than that from every such triangle. Welded copies
// get their representative's normal; each is worked out when first asked
// for and kept (so one object is not for several threads at once).
// How: the normals are spread onto a lattice of nodes half the radius apart
// (each to the 8 around its triangle's centre, trilinearly), blurred once by
// (1, 2, 1) / 4 along each axis, and read back trilinearly. That costs a few
// operations a vertex whatever the radius (summing the hundreds of vertices
// within it one by one was a third of the scan's rig build), and the normal
// turns continuously from vertex to vertex.
// Why a scale: a pull bent along the skin by each vertex's own normal
// follows the noise of a scanned or jittered surface (a 0.1 % jitter on
// 0.5 %-long edges tilts a normal by about 0.2 rad) and the creases of the
// skin, and neighbours bent different ways fold the triangles between them.
class NormalsAtScale {
 public:
  // Throws InputError when `over` does not have one entry per vertex or the
  // radius is not above 0. Keeps references to mesh and topo. A radius so
  // small that the lattice would have more than 64 nodes for each of those
  // triangles is widened to that (no smoothing is left to do there anyway).
  NormalsAtScale(const Mesh& mesh, const Topology& topo, const std::vector<char>& over, double radius);
  Vec3 operator()(int v) const;

 private:
  // The lattice node at (i, j, k), or -1 outside.
  long node(int i, int j, int k) const;
  // f(node, trilinear weight) for the nodes round the lattice point u (in
  // steps from node (0, 0, 0)) that lie in the lattice.
  template <class F>
  void for_each_node(const Vec3& u, F&& f) const;
  // The normal at the point p.
  Vec3 at(const Vec3& p) const;

  const Mesh& mesh_;
  const Topology& topo_;
  Vec3 low_ = Vec3::Zero();  // the lattice's node (0, 0, 0)
  double step_ = 1;
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<Vec3> sums_;  // by node
  mutable std::vector<Vec3> known_;  // by representative, once done_
  mutable std::vector<char> done_;
};

}  // namespace facerig
