#include "facerig/mesh.hpp"

#include <cmath>
#include <string>

namespace facerig {

void validate(const Mesh& mesh) {
  const Eigen::Index n = mesh.vertices.rows();
  if (n == 0) throw InputError("the mesh has no vertices");
  if (mesh.triangles.rows() == 0) throw InputError("the mesh has no faces (only points or edges)");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!mesh.vertices.row(i).allFinite())
      throw InputError("vertex " + std::to_string(i) + " has a non-finite (NaN or infinite) coordinate");
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= n)
    throw InputError("a face refers to a vertex index outside 0.." + std::to_string(n - 1));
  if (mesh.corner_uvs.rows() != 0 && mesh.corner_uvs.rows() != 3 * mesh.triangles.rows())
    throw InputError("corner UVs must have 3 rows per triangle");
  if (!mesh.triangle_material.empty() &&
      mesh.triangle_material.size() != static_cast<size_t>(mesh.triangles.rows()))
    throw InputError("triangle materials must have one entry per triangle");
  if (mesh.vertex_colours.rows() != 0 && mesh.vertex_colours.rows() != n)
    throw InputError("vertex colours must have one row per vertex");
  if (!mesh.vertex_colours.allFinite()) throw InputError("a vertex colour is not finite (NaN or infinite)");
}

void MeshBuilder::add_polygon(const std::vector<int>& corners,
                              const std::vector<Eigen::Vector2d>* uvs, int material) {
  for (size_t k = 1; k + 1 < corners.size(); ++k) {
    const size_t fan[3] = {0, k, k + 1};
    triangles_.emplace_back(corners[fan[0]], corners[fan[1]], corners[fan[2]]);
    for (size_t c : fan) uvs_.push_back(uvs ? (*uvs)[c] : Eigen::Vector2d::Zero());
    material_.push_back(material);
  }
}

Mesh MeshBuilder::finish(bool has_uvs) const {
  Mesh mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(vertices_.size()), 3);
  for (size_t i = 0; i < vertices_.size(); ++i) mesh.vertices.row(i) = vertices_[i].transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(triangles_.size()), 3);
  for (size_t t = 0; t < triangles_.size(); ++t) mesh.triangles.row(t) = triangles_[t].transpose();
  if (has_uvs) {
    mesh.corner_uvs.resize(static_cast<Eigen::Index>(uvs_.size()), 2);
    for (size_t c = 0; c < uvs_.size(); ++c) mesh.corner_uvs.row(c) = uvs_[c].transpose();
  }
  if (!materials_.empty()) mesh.triangle_material = material_;
  if (!colours_.empty() && colours_.size() == vertices_.size()) {
    mesh.vertex_colours.resize(static_cast<Eigen::Index>(colours_.size()), 3);
    for (size_t i = 0; i < colours_.size(); ++i) mesh.vertex_colours.row(i) = colours_[i].transpose();
  }
  mesh.materials = materials_;
  return mesh;
}

std::vector<Vec3> positions(const Mesh& mesh, const std::vector<int>& vertices) {
  std::vector<Vec3> out;
  out.reserve(vertices.size());
  for (int v : vertices) out.emplace_back(mesh.vertices.row(v).transpose());
  return out;
}

}  // namespace facerig
