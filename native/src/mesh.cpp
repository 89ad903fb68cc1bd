#include "facerig/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace facerig {
namespace {

// A face reaching absurdly far from the rest of the mesh (a corrupt vertex
// at 1e30) would set the mesh's size alone, and every tolerance downstream
// is a fraction of that size: the head would weld into one point and be
// refused as "too small to be a head (1 vertices ...)", which misleads.
// "Absurdly far": more than 1e4 times the median distance of the faces'
// vertices from their median point, far beyond any part of a head or body
// (a loose vertex no face uses is ignored by every stage, so it may be anywhere).
void reject_far_vertex(const Mesh& mesh) {
  const Eigen::Index n = mesh.vertices.rows();
  std::vector<char> used(static_cast<size_t>(n), 0);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) used[static_cast<size_t>(mesh.triangles(t, c))] = 1;
  std::vector<double> values;
  values.reserve(static_cast<size_t>(n));
  auto median = [&]() {
    std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
    return values[values.size() / 2];
  };
  Vec3 middle;
  for (int k = 0; k < 3; ++k) {
    values.clear();
    for (Eigen::Index i = 0; i < n; ++i)
      if (used[i]) values.push_back(mesh.vertices(i, k));
    middle[k] = median();
  }
  values.clear();
  for (Eigen::Index i = 0; i < n; ++i)
    if (used[i]) values.push_back((mesh.vertices.row(i).transpose() - middle).norm());
  const double typical = median();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = (mesh.vertices.row(i).transpose() - middle).norm();
    if (used[i] && typical > 0 && !(d <= 1e4 * typical)) {
      char line[200];
      std::snprintf(line, sizeof line, "vertex %lld lies absurdly far from the rest of the mesh (%.3g away; the "
                    "mesh is about %.3g across): a stray vertex?", static_cast<long long>(i), d, 2 * typical);
      throw InputError(line);
    }
  }
}

}  // namespace

void validate(const Mesh& mesh) {
  const Eigen::Index n = mesh.vertices.rows();
  if (n == 0) throw InputError("the mesh has no vertices");
  if (mesh.triangles.rows() == 0) throw InputError("the mesh has no faces (only points or edges)");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!mesh.vertices.row(i).allFinite())
      throw InputError("vertex " + std::to_string(i) + " has a non-finite (NaN or infinite) coordinate");
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= n)
    throw InputError("a face refers to a vertex index outside 0.." + std::to_string(n - 1));
  reject_far_vertex(mesh);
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

std::vector<Eigen::Vector3i> triangles_within(const Mesh& mesh, const std::vector<char>& mask) {
  std::vector<Eigen::Vector3i> out;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3i c = mesh.triangles.row(t).transpose();
    if (mask[c[0]] && mask[c[1]] && mask[c[2]]) out.push_back(c);
  }
  return out;
}

bool faces_back(const Points& rest, const Points& x, const Eigen::Vector3i& c) {
  const Vec3 before = triangle_normal(rest, c);
  return before.squaredNorm() > 0 && before.dot(triangle_normal(x, c)) <= 0;
}

bool turned_over(const Mesh& mesh, const Points& x, Eigen::Index t) {
  return faces_back(mesh.vertices, x, mesh.triangles.row(t).transpose());
}

}  // namespace facerig
