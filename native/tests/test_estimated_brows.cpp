// Brow ends estimated where no texture showed them: on the skin, above the
// eye corners; found ones kept.
#include <gtest/gtest.h>

#include "facerig/estimated_brows.hpp"
#include "test_ball_face.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

constexpr Landmark kBrows[] = {Landmark::brow_inner_L, Landmark::brow_inner_R, Landmark::brow_outer_L,
                               Landmark::brow_outer_R};

Landmarks without_brows() {
  Landmarks l = ball_face_landmarks();
  for (Landmark k : kBrows) {
    l[k].found = false;
    l[k].reason = "no texture";
  }
  return l;
}

TEST(EstimatedBrows, MissingOnesLieOnTheSkinAboveTheirEyeCorners) {
  // The proportional place floats off a ball (its depth is a guess); the
  // estimate lies on the ball, its mirror pairs mirror images.
  const Mesh head = icosphere(8.0, 4);
  const std::vector<char> skin(static_cast<size_t>(head.vertices.rows()), 1);
  const HeadFrame f = ball_face_frame();
  const Landmarks l = without_brows();
  std::vector<std::string> notes;
  const Landmarks out = with_estimated_brows(head, skin, l, f, notes);
  EXPECT_EQ(notes.size(), 4u);
  for (Landmark k : kBrows) {
    SCOPED_TRACE(landmark_name(k));
    ASSERT_TRUE(out[k].found);
    EXPECT_EQ(out[k].reason, "estimated");
    EXPECT_EQ(out[k].vertex, -1);
    // (a chord of the icosphere's triangles lies within 0.5 % inside the ball)
    EXPECT_NEAR(out[k].position.norm(), 8.0, 0.04);
    EXPECT_GT(std::abs(f.local(proportional_brow(l, f, k)).z() - f.local(out[k].position).z()), 0.05);
    const bool inner = k == Landmark::brow_inner_L || k == Landmark::brow_inner_R;
    const bool left = k == Landmark::brow_inner_L || k == Landmark::brow_outer_L;
    const Landmark corner = inner ? (left ? Landmark::eye_inner_L : Landmark::eye_inner_R)
                                  : (left ? Landmark::eye_outer_L : Landmark::eye_outer_R);
    EXPECT_GT(out[k].position.y(), l[corner].position.y() + 0.05 * f.width);
  }
  for (auto [a, b] : {std::pair{Landmark::brow_inner_L, Landmark::brow_inner_R},
                      std::pair{Landmark::brow_outer_L, Landmark::brow_outer_R}}) {
    const Vec3 mirrored(-out[b].position.x(), out[b].position.y(), out[b].position.z());
    EXPECT_LT((out[a].position - mirrored).norm(), 0.05);
  }
}

TEST(EstimatedBrows, FoundOnesAreKeptAndOnesOnTheMidlineReplaced) {
  const Mesh head = icosphere(8.0, 4);
  const std::vector<char> skin(static_cast<size_t>(head.vertices.rows()), 1);
  const HeadFrame f = ball_face_frame();
  Landmarks l = ball_face_landmarks();
  std::vector<std::string> notes;
  const Landmarks kept = with_estimated_brows(head, skin, l, f, notes);
  EXPECT_TRUE(notes.empty());
  for (Landmark k : kBrows) EXPECT_EQ(kept[k].position, l[k].position);
  // An inner end found within a quarter of the inner corner's distance from
  // the midline (brows whose colour runs together) is estimated anew.
  l[Landmark::brow_inner_L].position = on_ball(0.2, 3.2);
  EXPECT_FALSE(usable_brow(l, f, Landmark::brow_inner_L));
  const Landmarks out = with_estimated_brows(head, skin, l, f, notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("midline"), std::string::npos) << notes[0];
  EXPECT_GT(out[Landmark::brow_inner_L].position.x(), 0.5);
  EXPECT_EQ(out[Landmark::brow_inner_R].position, l[Landmark::brow_inner_R].position);
}

TEST(EstimatedBrows, WithNoSkinThereTheProportionalPlaceStands) {
  // A mask cut off above the eyes: nothing for the ray to meet.
  const Mesh head = icosphere(8.0, 4);
  std::vector<char> skin(static_cast<size_t>(head.vertices.rows()), 0);
  for (Eigen::Index v = 0; v < head.vertices.rows(); ++v) skin[v] = head.vertices(v, 1) < 2.5;
  const HeadFrame f = ball_face_frame();
  const Landmarks l = without_brows();
  std::vector<std::string> notes;
  const Landmarks out = with_estimated_brows(head, skin, l, f, notes);
  for (Landmark k : kBrows) {
    ASSERT_TRUE(out[k].found);
    EXPECT_LT((out[k].position - f.world(proportional_brow(l, f, k))).norm(), 1e-12);
  }
  ASSERT_EQ(notes.size(), 4u);
  EXPECT_NE(notes[0].find("no skin"), std::string::npos) << notes[0];
}

}  // namespace
}  // namespace facerig::testing
