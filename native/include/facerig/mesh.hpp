#pragma once
// The mesh every stage reads: plain arrays, triangles only, optional per-corner
// UVs and materials. Built from numpy arrays (bindings) or an OBJ file.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

namespace facerig {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using CornerUVs = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using Vec3 = Eigen::Vector3d;

// Bad input that the user can fix: the message is one line, meant for them.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Material {
  std::string name;
  std::string texture_path;  // empty when the material has no image
};

struct Mesh {
  Points vertices;               // V x 3, in the caller's own axes and units
  Triangles triangles;           // T x 3, indices into vertices
  CornerUVs corner_uvs;          // 3T x 2 (corner c of triangle t at row 3t+c), or empty
  std::vector<int> triangle_material;  // T entries (index into materials), or empty
  std::vector<Material> materials;
  Points vertex_colours;         // V x 3 RGB in 0..1 (OBJ "v x y z r g b", colour attributes), or empty
};

// The positions of the given vertices (for point queries such as SpatialGrid).
std::vector<Vec3> positions(const Mesh& mesh, const std::vector<int>& vertices);

// The triangles (corner triples) whose three corners all lie in `mask` (one
// entry per vertex): a part's own surface, such as the skin's.
std::vector<Eigen::Vector3i> triangles_within(const Mesh& mesh, const std::vector<char>& mask);

// The triangle with corners c (rows of x): its normal, twice its area long.
// (inline: the fold tests ask for it hundreds of thousands of times a rig)
inline Vec3 triangle_normal(const Points& x, const Eigen::Vector3i& c) {
  const Vec3 a = x.row(c[0]).transpose();
  return (x.row(c[1]).transpose() - a).cross(x.row(c[2]).transpose() - a);
}

// Whether the triangle with corners c (rows of `rest` and `x`), not
// degenerate at rest, faces the other way at x, or has no area there.
bool faces_back(const Points& rest, const Points& x, const Eigen::Vector3i& c);
// The same for triangle t of the mesh, at rest in mesh.vertices.
bool turned_over(const Mesh& mesh, const Points& x, Eigen::Index t);

// Checks what every stage relies on and throws InputError with the reason:
// at least one triangle, indices in range, finite coordinates, no face
// reaching absurdly far from the rest, UV/material arrays of matching size,
// finite vertex colours.
void validate(const Mesh& mesh);

// Accumulates polygons and splits them into triangle fans, so the OBJ reader
// and the bindings treat quads and n-gons the same way.
class MeshBuilder {
 public:
  void add_vertex(const Vec3& p) { vertices_.push_back(p); }
  void add_vertex_colour(const Vec3& rgb) { colours_.push_back(rgb); }
  // corners: vertex indices in order; uvs: one per corner, or null.
  void add_polygon(const std::vector<int>& corners, const std::vector<Eigen::Vector2d>* uvs,
                   int material);
  void add_material(Material m) { materials_.push_back(std::move(m)); }
  // has_uvs: keep per-corner UVs (polygons added without UVs get (0, 0)).
  // Vertex colours are kept when every vertex got one.
  Mesh finish(bool has_uvs) const;

 private:
  std::vector<Vec3> vertices_, colours_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<Eigen::Vector2d> uvs_;
  std::vector<int> material_;
  std::vector<Material> materials_;
};

}  // namespace facerig
