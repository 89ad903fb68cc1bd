// The OBJ reader: polygons to triangle fans, corner UVs, MTL textures.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "facerig/obj_reader.hpp"
#include "test_files.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

namespace fs = std::filesystem;
using namespace facerig::testing;

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// A quad, a pentagon and a triangle side by side in the z = 0 plane; vertex
// k has UV (k / 10, 1 - k / 10) (vt index = v index), so every triangle
// corner's UV tells which file vertex it came from.
const char* kObj = R"(# test
mtllib skin.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
v 3 0 0
v 3.5 1 0
v 2.5 2 0
v 1.5 1 0
v 4 0 0
v 5 0 0
v 4.5 1 0
vt 0.0 1.0
vt 0.1 0.9
vt 0.2 0.8
vt 0.3 0.7
vt 0.4 0.6
vt 0.5 0.5
vt 0.6 0.4
vt 0.7 0.3
vt 0.8 0.2
vt 0.9 0.1
vt 1.0 0.0
vt 0.05 0.05
usemtl skin
f 1/1 2/2 3/3 4/4
f 5/5 6/6 7/7 8/8 9/9
f 10/10 11/11 12/12
)";

TEST(ObjReader, PolygonsUvsAndTexture) {
  TempDir dir;
  fs::create_directories(dir.path() / "textures");
  write(dir.path() / "head.obj", kObj);
  write(dir.path() / "skin.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd textures/skin.png\n");
  write(dir.path() / "textures" / "skin.png", "not really a png");

  const Mesh m = read_obj((dir.path() / "head.obj").string());
  ASSERT_EQ(m.vertices.rows(), 12);
  // Quad -> 2, pentagon -> 3, triangle -> 1.
  ASSERT_EQ(m.triangles.rows(), 6);
  EXPECT_NO_THROW(validate(m));
  // Vertices keep the file's order.
  EXPECT_TRUE(vertex(m, 6).isApprox(Vec3(3.5, 1, 0)));
  EXPECT_TRUE(vertex(m, 11).isApprox(Vec3(4.5, 1, 0)));
  // Fans cover each polygon exactly: total area 1 (quad) + pentagon + 0.5.
  // Pentagon (2,0) (3,0) (3.5,1) (2.5,2) (1.5,1), shoelace area = 2.5.
  EXPECT_NEAR(total_area(m), 1.0 + 2.5 + 0.5, 1e-9);
  // Every triangle is one of the three polygons' and faces +z (winding kept).
  std::map<int, int> per_polygon;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const int a = m.triangles(t, 0), b = m.triangles(t, 1), c = m.triangles(t, 2);
    const int poly = a < 4 ? 0 : (a < 9 ? 1 : 2);
    for (int v : {a, b, c}) EXPECT_EQ(v < 4 ? 0 : (v < 9 ? 1 : 2), poly) << "triangle " << t;
    ++per_polygon[poly];
    EXPECT_GT((vertex(m, b) - vertex(m, a)).cross(vertex(m, c) - vertex(m, a)).z(), 0) << "triangle " << t;
  }
  EXPECT_EQ(per_polygon, (std::map<int, int>{{0, 2}, {1, 3}, {2, 1}}));
  // Corner UVs: 3 per triangle, each the UV of its corner's vertex.
  ASSERT_EQ(m.corner_uvs.rows(), 18);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int v = m.triangles(t, c);
      const Eigen::Vector2d expected = v == 11 ? Eigen::Vector2d(0.05, 0.05) : Eigen::Vector2d(v / 10.0, 1 - v / 10.0);
      EXPECT_TRUE(m.corner_uvs.row(3 * t + c).transpose().isApprox(expected, 1e-6))
          << "triangle " << t << " corner " << c << ": " << m.corner_uvs.row(3 * t + c);
    }
  // The material's image, resolved against the OBJ's folder.
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(fs::path(m.materials[0].texture_path).lexically_normal(),
            (dir.path() / "textures" / "skin.png").lexically_normal());
  EXPECT_TRUE(fs::exists(m.materials[0].texture_path));
  ASSERT_EQ(m.triangle_material.size(), 6u);
  for (int mat : m.triangle_material) EXPECT_EQ(mat, 0);
}

TEST(ObjReader, PlainTrianglesWithoutUvsOrMaterials) {
  TempDir dir;
  write(dir.path() / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n");
  const Mesh m = read_obj((dir.path() / "tri.obj").string());
  EXPECT_EQ(m.vertices.rows(), 4);
  EXPECT_EQ(m.triangles.rows(), 2);
  EXPECT_EQ(m.corner_uvs.rows(), 0);
  EXPECT_TRUE(m.materials.empty());
  EXPECT_TRUE(m.triangle_material.empty());
  EXPECT_NO_THROW(validate(m));
}

TEST(ObjReader, NonManifoldFileKeepsItsVertexIndices) {
  // Three triangles on one edge: OpenMesh cannot attach the third and
  // duplicates its corners; the reader maps them back to the file's vertices.
  TempDir dir;
  write(dir.path() / "fin.obj",
        "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  const Mesh m = read_obj((dir.path() / "fin.obj").string());
  EXPECT_EQ(m.vertices.rows(), 5);
  ASSERT_EQ(m.triangles.rows(), 3);
  EXPECT_LT(m.triangles.maxCoeff(), 5);
  std::set<int> corners(m.triangles.data(), m.triangles.data() + m.triangles.size());
  EXPECT_EQ(corners, (std::set<int>{0, 1, 2, 3, 4}));
}

TEST(ObjReader, MissingFileIsAnInputError) {
  const std::string path = (fs::temp_directory_path() / "facerig_no_such_dir" / "missing.obj").string();
  try {
    read_obj(path);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.obj"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace facerig
