// What the detector does with input that is not a usable head: it throws
// InputError with a message for the user, and never crashes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "facerig/landmarks.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

// Runs detect_landmarks and returns the InputError's message ("" = no throw).
std::string input_error_of(const Mesh& m) {
  try {
    detect_landmarks(m);
  } catch (const InputError& e) {
    return e.what()[0] ? e.what() : "(empty message)";
  }
  return "";
}

TEST(BadInput, EmptyMesh) {
  const std::string why = input_error_of(Mesh{});
  EXPECT_NE(why.find("no vertices"), std::string::npos) << why;
}

TEST(BadInput, VerticesWithoutTriangles) {
  Mesh m;
  m.vertices = Points::Random(10, 3);
  const std::string why = input_error_of(m);
  EXPECT_NE(why.find("no faces"), std::string::npos) << why;
}

TEST(BadInput, NaNCoordinate) {
  Mesh m = icosphere(1.0, 2);
  m.vertices(17, 1) = std::numeric_limits<double>::quiet_NaN();
  const std::string why = input_error_of(m);
  EXPECT_NE(why.find("vertex 17"), std::string::npos) << why;
  m.vertices(17, 1) = std::numeric_limits<double>::infinity();
  EXPECT_NE(input_error_of(m).find("non-finite"), std::string::npos);
}

TEST(BadInput, TriangleIndexOutOfRange) {
  Mesh m = icosphere(1.0, 2);
  m.triangles(5, 2) = static_cast<int>(m.vertices.rows());
  std::string why = input_error_of(m);
  EXPECT_NE(why.find("outside"), std::string::npos) << why;
  m.triangles(5, 2) = -1;
  why = input_error_of(m);
  EXPECT_NE(why.find("outside"), std::string::npos) << why;
}

TEST(BadInput, MismatchedUvAndMaterialArrays) {
  Mesh m = icosphere(1.0, 1);
  m.corner_uvs = CornerUVs::Zero(5, 2);
  EXPECT_NE(input_error_of(m).find("UV"), std::string::npos);
  m.corner_uvs.resize(0, 2);
  m.triangle_material = {0, 0};
  EXPECT_NE(input_error_of(m).find("material"), std::string::npos);
}

TEST(BadInput, TinyCubeIsTooSmallToBeAHead) {
  // 8 vertices: the frame refuses it with the reason.
  const std::string why = input_error_of(cube(1.0, 1));
  EXPECT_NE(why.find("too small"), std::string::npos) << why;
}

// What a non-face gives: an InputError whose message says why (too small,
// no nose, not a face), or landmarks that are at least well formed: vertex
// indices in range, positions those vertices', confidences in [0, 1],
// reasons for the missing ones. Returns the message ("" when it returned).
std::string expect_refused_or_well_formed(const Mesh& m) {
  try {
    const Detection d = detect_landmarks(m);
    for (int i = 0; i < kLandmarkCount; ++i) {
      const LandmarkPoint& p = d.landmarks.points[i];
      const char* name = landmark_name(static_cast<Landmark>(i));
      if (!p.found) {
        EXPECT_FALSE(p.reason.empty()) << name;
        continue;
      }
      EXPECT_GE(p.vertex, 0) << name;
      EXPECT_LT(p.vertex, m.vertices.rows()) << name;
      if (p.vertex >= 0 && p.vertex < m.vertices.rows()) EXPECT_TRUE(p.position.isApprox(vertex(m, p.vertex))) << name;
      EXPECT_GE(p.confidence, 0.0) << name;
      EXPECT_LE(p.confidence, 1.0) << name;
    }
    return "";
  } catch (const InputError& e) {
    const std::string why = e.what();
    EXPECT_TRUE(why.find("nose") != std::string::npos || why.find("face") != std::string::npos ||
                why.find("head") != std::string::npos)
        << "the message should say why the mesh is not a face: " << why;
    return why;
  }
}

TEST(BadInput, DenseCubeIsRefusedAsNotAFace) {
  // A cube of 6 x 16 x 16 quads: plenty of vertices, perfectly symmetric,
  // nothing like a face: nothing stands out like a nose.
  const std::string why = expect_refused_or_well_formed(cube(1.0, 16));
  EXPECT_NE(why.find("not look like a face"), std::string::npos) << (why.empty() ? "returned" : why);
}

TEST(BadInput, SphereIsRefusedAsNotAFace) {
  const std::string why = expect_refused_or_well_formed(icosphere(1.0, 4));
  EXPECT_NE(why.find("not look like a face"), std::string::npos) << (why.empty() ? "returned" : why);
}

TEST(BadInput, FlatGridHasNoNose) {
  // An open plane: nothing protrudes along any direction in its mirror plane.
  const std::string why = input_error_of(flat_grid(30, 1.0));
  EXPECT_NE(why.find("no nose"), std::string::npos) << (why.empty() ? "returned" : why);
}

}  // namespace
}  // namespace facerig
