// Inputs the fuzzers (native/fuzz, scripts/fuzz.sh) found, each once a crash,
// undefined behaviour or a near-hang; now each gives a clean InputError or a
// well-formed result. A new finding gets its case here, reduced to what matters.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/obj_reader.hpp"
#include "facerig/visibility.hpp"
#include "test_files.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

std::string fuzz_data(const std::string& name) {
  return std::string(FACERIG_SOURCE_DIR) + "/native/tests/data/fuzz/" + name;
}

std::string write_obj(const TempDir& dir, const std::string& text) {
  const std::string path = (dir.path() / "found.obj").string();
  std::ofstream(path) << text;
  return path;
}

// fuzz_obj_reader: a colour above 1 ("v x y z 0 5 1", or a file written
// 0-255) went through OpenMesh's unchecked float-to-byte cast (undefined
// behaviour; the sanitizer build stopped there). The reader now reads the
// colours itself, as floats, kept to Mesh's 0..1.
TEST(FuzzRegressions, ObjVertexColourOutsideZeroToOne) {
  TempDir dir;
  const Mesh m = read_obj(write_obj(dir, "v 0 0 0 0 5 1\nv 1 0 0 -0.5 0.5 2\nv 0 1 0 0.25 0.5 0.75\nf 1 2 3\n"));
  ASSERT_EQ(m.vertex_colours.rows(), 3);
  EXPECT_EQ(m.vertex_colours.row(0), Eigen::RowVector3d(0, 1, 1));
  EXPECT_EQ(m.vertex_colours.row(1), Eigen::RowVector3d(0, 0.5, 1));
  // In range, the file's value exactly (no longer rounded to 1/255 steps).
  EXPECT_EQ(m.vertex_colours.row(2), Eigen::RowVector3d(0.25, 0.5, 0.75));
}

// fuzz_obj_reader: "vc" lines (colours without vertices) made OpenMesh's
// colour list longer than its vertex list, and a face naming one of the
// extra vertices wrote its colour past the end of the mesh's colour array.
// "vc" is not standard OBJ and is ignored; faces naming missing vertices are
// dropped, as before.
TEST(FuzzRegressions, ObjColoursWithoutVertices) {
  TempDir dir;
  const Mesh none = read_obj(write_obj(dir, "vc 0 0 1\nf 1 2 3\n"));
  EXPECT_EQ(none.vertices.rows(), 0);
  EXPECT_EQ(none.vertex_colours.rows(), 0);
  const Mesh m = read_obj(write_obj(dir, "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvc 1 1 1\nf 1 2 3\nf 1 2 4\n"));
  EXPECT_EQ(m.triangles.rows(), 1);
  ASSERT_EQ(m.vertex_colours.rows(), 3);
  EXPECT_EQ(m.vertex_colours, Points::Identity(3, 3));
}

// fuzz_obj_reader: a face corner without a vertex index ("f /1 ...") failed
// an assert inside Debian's OpenMesh and aborted the process.
TEST(FuzzRegressions, ObjFaceCornerWithoutVertexIndex) {
  TempDir dir;
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";
  for (const std::string face : {"f /1 2 3", "f\t/1/1 2 3", "  f //1 2 3", "f 1 2 /1"}) {
    try {
      read_obj(write_obj(dir, head + face + "\n"));
      ADD_FAILURE() << "'" << face << "' was read";
    } catch (const InputError& e) {
      const std::string why = e.what();
      EXPECT_NE(why.find("line 5"), std::string::npos) << why;
      EXPECT_NE(why.find("no vertex index"), std::string::npos) << why;
    }
  }
  // The valid corner forms still read.
  const Mesh m = read_obj(write_obj(dir, head + "vn 0 0 1\nf 1/1/1 2//1 3/1\n"));
  EXPECT_EQ(m.triangles.rows(), 1);
}

// fuzz_detect: the nose is seen at a surface sample; on large triangles no
// vertex lay within the reach the frame looked for the tip in, so the tip
// was vertex -1 (read out of bounds). Now the reach extends to the nearest vertex.
TEST(FuzzRegressions, NoseSeenFarFromEveryVertex) {
  const Mesh m = read_obj(fuzz_data("nose_far_from_vertices.obj"));
  const Topology topo = build_topology(m, default_weld_tolerance(m));
  const HeadFrame f = detect_frame(m, topo, largest_part_mask(m, topo), {});
  ASSERT_GE(f.nose_vertex, 0);
  ASSERT_LT(f.nose_vertex, m.vertices.rows());
  EXPECT_EQ(f.nose, vertex(m, f.nose_vertex));
  try {
    detect_landmarks(m);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face"), std::string::npos) << e.what();
  }
}

// fuzz_detect: a degenerate head whose frame width came out 100 times
// smaller than the mesh made the front-visibility depth buffer a billion
// cells (a 162-vertex mesh took 11 s and 950 MB). The buffer now has at
// most 1024 cells a side, whatever the pixel asked for.
TEST(FuzzRegressions, TinyPixelKeepsTheVisibilityBufferSmall) {
  const Mesh m = make_mesh({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}}, {{0, 1, 2}});
  // 1e-7: 1e14 cells before, which no machine could allocate.
  const std::vector<char> seen = visible_along(m, Vec3::UnitZ(), Vec3::UnitY(), 1e-7, 1e-3);
  EXPECT_EQ(seen, std::vector<char>(3, 1));
}

}  // namespace
}  // namespace facerig::testing
