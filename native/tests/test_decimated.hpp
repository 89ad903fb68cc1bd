#pragma once
// A mesh decimated by OpenMesh's quadric decimater: a third kind of
// irregular triangulation (after the meshes' own and Blender's collapse),
// large triangles where the surface is flat and few vertices round small
// features such as the eyelids' rims.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig::testing {

// `mesh` with about `share` of its triangles left (each part decimated
// alone: edge collapses never join parts); UVs and materials dropped.
inline Mesh decimated(const Mesh& mesh, double share) {
  using OM = OpenMesh::TriMesh_ArrayKernelT<>;
  OM om;
  std::vector<OM::VertexHandle> handle;
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    handle.push_back(om.add_vertex(OM::Point(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2))));
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    om.add_face(handle[mesh.triangles(t, 0)], handle[mesh.triangles(t, 1)], handle[mesh.triangles(t, 2)]);
  OpenMesh::Decimater::DecimaterT<OM> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OM>::Handle quadric;
  decimater.add(quadric);
  decimater.initialize();
  decimater.decimate_to_faces(0, static_cast<size_t>(share * static_cast<double>(om.n_faces())));
  om.garbage_collection();
  Mesh out;
  out.vertices.resize(static_cast<Eigen::Index>(om.n_vertices()), 3);
  for (const auto v : om.vertices()) {
    const OM::Point p = om.point(v);
    out.vertices.row(v.idx()) << p[0], p[1], p[2];
  }
  out.triangles.resize(static_cast<Eigen::Index>(om.n_faces()), 3);
  for (const auto f : om.faces()) {
    int k = 0;
    for (const auto v : om.fv_range(f)) out.triangles(f.idx(), k++) = v.idx();
  }
  return out;
}

}  // namespace facerig::testing
