// The head frame and the geometric landmarks on real heads (../shared/data),
// in their own pose and turned, tilted and rescaled. Skipped when ../shared
// is not beside the source tree.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <random>
#include <sstream>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/texture.hpp"
#include "test_heads.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

// A pose of the file's head: p -> scale * R p + scale * shift.
struct Pose {
  std::string name;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Vec3 shift = Vec3::Zero();
};

// (x, y, z) -> (x, -z, y): the +Y-up file turned to +Z up, facing -Y.
Eigen::Matrix3d z_up() {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return R;
}

// 20 degrees about a random (seeded, so repeatable) axis.
Eigen::Matrix3d tilt_20() {
  std::mt19937 rng(20);
  std::normal_distribution<double> g(0.0, 1.0);
  const Vec3 axis = Vec3(g(rng), g(rng), g(rng)).normalized();
  return Eigen::AngleAxisd(20.0 * M_PI / 180.0, axis).toRotationMatrix();
}

std::vector<Pose> poses() {
  return {
      {"as_in_file", Eigen::Matrix3d::Identity(), 1.0, Vec3::Zero()},
      {"z_up", z_up(), 1.0, Vec3::Zero()},
      {"z_up_tilted_20deg", tilt_20() * z_up(), 1.0, Vec3(3, -2, 1)},
      {"scaled_0.01", Eigen::Matrix3d::Identity(), 0.01, Vec3::Zero()},
      {"z_up_tilted_scaled_100", tilt_20() * z_up(), 100.0, Vec3(-1, 0.5, 2)},
  };
}

Mesh posed(const Mesh& m, const Pose& p) { return transformed(m, p.R, p.scale, p.scale * p.shift); }
Vec3 posed(const Vec3& x, const Pose& p) { return p.scale * (p.R * x + p.shift); }

// detect_landmarks of a head in a pose, computed once per test run.
const Detection& detection(const Head& h, const Pose& p) {
  if (p.name == "as_in_file") return detect_as_in_file(h);
  static std::map<std::string, std::unique_ptr<Detection>> cache;
  auto& slot = cache[h.obj + "|" + p.name];
  if (!slot) slot = std::make_unique<Detection>(detect_landmarks(posed(*load_head(h), p)));
  return *slot;
}

// The frame that detect_frame alone gives (before the detector's pitch refinement).
HeadFrame frame_only(const Head& h, const Pose& p) {
  const Mesh m = posed(*load_head(h), p);
  const Topology t = build_topology(m, default_weld_tolerance(m));
  return detect_frame(m, t, largest_part_mask(m, t), {});
}

struct HeadPose {
  const Head* head;
  Pose pose;
};

// Readable parameters in gtest's messages (instead of a byte dump).
void PrintTo(const HeadPose& p, std::ostream* os) { *os << p.head->name << ", " << p.pose.name; }

std::string short_name(const Head* h) { return h == &kIct ? "ict" : (h == &kLee ? "lee" : "other"); }

std::string pose_name(const ::testing::TestParamInfo<HeadPose>& info) {
  std::string s = short_name(info.param.head) + "_" + info.param.pose.name;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

std::vector<HeadPose> head_poses() {
  std::vector<HeadPose> out;
  for (const Head* h : {&kIct, &kLee})
    for (const Pose& p : poses()) out.push_back({h, p});
  return out;
}

class HeadInPose : public ::testing::TestWithParam<HeadPose> {};

// Both files are +Y up with the face towards +Z. 15 degrees: the head
// frame's up comes from the mirror plane and the cranium/jaw widths, and the
// front is the nose's direction; a neutral head's nose points some 5-10
// degrees below the Frankfurt-plane front, so tighter would test the
// anatomy, not the detector; a wrong axis is off by 90 or 180.
constexpr double kAxisToleranceDeg = 15.0;

TEST_P(HeadInPose, FrameAxesFollowThePose) {
  const auto& [head, pose] = GetParam();
  FACERIG_REQUIRE_HEAD(*head);
  const Vec3 up = pose.R * Vec3::UnitY(), front = pose.R * Vec3::UnitZ();
  const HeadFrame f = frame_only(*head, pose);
  EXPECT_LT(angle_degrees(f.up, up), kAxisToleranceDeg) << "up " << f.up.transpose();
  EXPECT_LT(angle_degrees(f.front, front), kAxisToleranceDeg) << "front " << f.front.transpose();
  EXPECT_EQ(f.up_from, "detected");
  EXPECT_EQ(f.front_from, "detected");
  // Orthonormal and right-handed as documented (left = up x front).
  EXPECT_NEAR(f.up.norm(), 1.0, 1e-9);
  EXPECT_NEAR(f.front.norm(), 1.0, 1e-9);
  EXPECT_NEAR(f.up.dot(f.front), 0.0, 1e-9);
  EXPECT_TRUE(f.left.isApprox(f.up.cross(f.front), 1e-9));
  // The subject's left is +X in both files.
  EXPECT_LT(angle_degrees(f.left, pose.R * Vec3::UnitX()), kAxisToleranceDeg);
  // The width is a head's width in the pose's units: 1.2 to 3 inter-ocular distances.
  const double iod = load_reference(*head).iod() * pose.scale;
  EXPECT_GT(f.width, 1.2 * iod);
  EXPECT_LT(f.width, 3.0 * iod);

  // The frame the whole detector ends with (levelled by the eyes and mouth).
  const HeadFrame& g = detection(*head, pose).analysis.frame;
  EXPECT_LT(angle_degrees(g.up, up), kAxisToleranceDeg) << "levelled up " << g.up.transpose();
  EXPECT_LT(angle_degrees(g.front, front), kAxisToleranceDeg) << "levelled front " << g.front.transpose();
}

TEST_P(HeadInPose, NoseTipStaysPut) {
  // 3 % of the inter-ocular distance (about 3 mm on a real head): the nose
  // tip is the most forward vertex in the levelled frame, so a frame a few
  // degrees off moves it along the rounded tip by a millimetre or two.
  const auto& [head, pose] = GetParam();
  FACERIG_REQUIRE_HEAD(*head);
  const Reference ref = load_reference(*head);
  const LandmarkPoint& tip = detection(*head, pose).landmarks[Landmark::nose_tip];
  ASSERT_TRUE(tip.found) << tip.reason;
  const double nme = (tip.position - posed(*ref[Landmark::nose_tip], pose)).norm() / (ref.iod() * pose.scale);
  EXPECT_LT(nme, 0.03) << head->name << " " << pose.name << ": nose tip off by " << 100 * nme << " % IOD";
  // Pose invariance on its own (whatever the accuracy): the tip found in
  // this pose is the one found in the file's pose, within 1 % IOD (one or
  // two vertices on the rounded tip).
  const LandmarkPoint& home = detect_as_in_file(*head).landmarks[Landmark::nose_tip];
  ASSERT_TRUE(home.found) << home.reason;
  const double moved = (tip.position - posed(home.position, pose)).norm() / (ref.iod() * pose.scale);
  EXPECT_LT(moved, 0.01) << head->name << " " << pose.name << ": nose tip moved by " << 100 * moved
                         << " % IOD from where it is found in the file's own pose";
  // Positions are the vertex's, in the input's own coordinates.
  const Mesh m = posed(*load_head(*head), pose);
  ASSERT_GE(tip.vertex, 0);
  EXPECT_TRUE(tip.position.isApprox(vertex(m, tip.vertex), 1e-12));
}

INSTANTIATE_TEST_SUITE_P(RealHeads, HeadInPose, ::testing::ValuesIn(head_poses()), pose_name);

// Regression guard on the detector's accuracy against the hand-marked
// reference, in % of the inter-ocular distance: eyes, mouth and nose tip
// within the product's bar of 12 % (they are at 1-6 % on both heads today);
// the ear roots, which sit at 11-12 % on these heads and are the least
// certain reference points, within 15 %. Jaw hinges and nose wings are
// measured by scripts/bench_landmarks.py, not guarded here.
struct HeadParam {
  const Head* head;
};
void PrintTo(const HeadParam& p, std::ostream* os) { *os << p.head->name; }

class Accuracy : public ::testing::TestWithParam<HeadParam> {};

TEST_P(Accuracy, GeometricLandmarksNearTheReference) {
  const Head& head = *GetParam().head;
  FACERIG_REQUIRE_HEAD(head);
  const Reference ref = load_reference(head);
  const Detection& d = detection(head, poses().front());
  for (Landmark l : {Landmark::eye_outer_L, Landmark::eye_outer_R, Landmark::eye_inner_L, Landmark::eye_inner_R,
                     Landmark::mouth_corner_L, Landmark::mouth_corner_R, Landmark::nose_tip, Landmark::nose_wing_L,
                     Landmark::nose_wing_R, Landmark::ear_root_L, Landmark::ear_root_R}) {
    const LandmarkPoint& p = d.landmarks[l];
    ASSERT_TRUE(ref[l]) << landmark_name(l);
    if (!p.found) {
      ADD_FAILURE() << head.name << ": " << landmark_name(l) << " not found: " << p.reason;
      continue;
    }
    const double nme = (p.position - *ref[l]).norm() / ref.iod();
    const bool ear = l == Landmark::ear_root_L || l == Landmark::ear_root_R;
    // (the wings within half the general limit: the wing's side is a sharp
    // feature, and the groove-based point it replaced missed by 5-12 %)
    const bool wing = l == Landmark::nose_wing_L || l == Landmark::nose_wing_R;
    EXPECT_LT(nme, ear ? 0.15 : (wing ? 0.06 : 0.12)) << head.name << ": " << landmark_name(l) << " off by " << 100 * nme << " % IOD at "
                         << p.position.transpose() << " (reference " << ref[l]->transpose() << ")";
    EXPECT_GE(p.confidence, 0.0);
    EXPECT_LE(p.confidence, 1.0);
  }
}

TEST_P(Accuracy, LeftIsTheSubjectsLeft) {
  // L and R are the subject's own sides: +X in these files.
  const Head& head = *GetParam().head;
  FACERIG_REQUIRE_HEAD(head);
  const Detection& d = detection(head, poses().front());
  for (auto [l, r] : {std::pair{Landmark::eye_outer_L, Landmark::eye_outer_R},
                      std::pair{Landmark::eye_inner_L, Landmark::eye_inner_R},
                      std::pair{Landmark::mouth_corner_L, Landmark::mouth_corner_R},
                      std::pair{Landmark::ear_root_L, Landmark::ear_root_R}}) {
    if (!d.landmarks[l].found || !d.landmarks[r].found) continue;  // reported by the accuracy test
    EXPECT_GT(d.landmarks[l].position.x(), d.landmarks[r].position.x()) << landmark_name(l);
  }
}

TEST_P(Accuracy, WithoutColourTextureLandmarksAreMissingWithAReasonAndTimingsReported) {
  const Head& head = *GetParam().head;
  FACERIG_REQUIRE_HEAD(head);
  const Detection& d = detection(head, poses().front());
  for (int i = kGeometricCount; i < kLandmarkCount; ++i) {
    EXPECT_FALSE(d.landmarks.points[i].found) << landmark_name(static_cast<Landmark>(i));
    EXPECT_FALSE(d.landmarks.points[i].reason.empty()) << landmark_name(static_cast<Landmark>(i));
  }
  ASSERT_FALSE(d.timings_ms.empty());
  EXPECT_EQ(d.timings_ms.back().first, "total");
  for (const auto& [stage, ms] : d.timings_ms) EXPECT_GE(ms, 0.0) << stage;
  EXPECT_FALSE(d.traces.empty());
}

INSTANTIATE_TEST_SUITE_P(RealHeads, Accuracy, ::testing::Values(HeadParam{&kIct}, HeadParam{&kLee}),
                         [](const ::testing::TestParamInfo<HeadParam>& info) { return short_name(info.param.head); });

// The scan with its photographic texture: lips and brows from colour near
// the reference (today: lips 1-4.5 %, brow ends 1-11 % IOD; the brows' outer
// ends fade out in the photo and are the least certain).
TEST(LeePerrySmithTextured, TextureLandmarksNearTheReference) {
  FACERIG_REQUIRE_HEAD(kLee);
  const Mesh& mesh = *load_head(kLee);
  std::vector<std::string> problems;
  const std::vector<Texture> textures = load_material_textures(mesh, &problems);
  ASSERT_TRUE(problems.empty()) << problems.front();
  const Detection d = detect_landmarks(mesh, {}, textures);
  EXPECT_EQ(d.colours.source, "texture");
  const Reference ref = load_reference(kLee);
  expect_texture_landmarks_near(d, ref);
  for (int i = kGeometricCount; i < kLandmarkCount; ++i) {
    const LandmarkPoint& p = d.landmarks.points[i];
    const Landmark l = static_cast<Landmark>(i);
    EXPECT_GT(p.confidence, 0.0) << landmark_name(l);
    EXPECT_LE(p.confidence, 1.0) << landmark_name(l);
  }
  // The mouth corners combine shape and colour: no worse than the tripwire.
  for (Landmark l : {Landmark::mouth_corner_L, Landmark::mouth_corner_R})
    EXPECT_LT((d.landmarks[l].position - *ref[l]).norm() / ref.iod(), 0.06) << landmark_name(l);
  bool timed = false;
  for (const auto& [stage, ms] : d.timings_ms) timed |= stage == "texture";
  EXPECT_TRUE(timed);
}

TEST(MediaPipeFace, HasNoEarsAndSaysWhy) {
  // A face mask without ears: the ear roots and jaw hinges come out missing,
  // each with a reason for the user.
  FACERIG_REQUIRE_HEAD(kMediaPipe);
  const Detection d = detect_landmarks(*load_head(kMediaPipe));
  for (Landmark l : {Landmark::ear_root_L, Landmark::ear_root_R, Landmark::jaw_hinge_L, Landmark::jaw_hinge_R}) {
    EXPECT_FALSE(d.landmarks[l].found) << landmark_name(l) << " at vertex " << d.landmarks[l].vertex;
    EXPECT_FALSE(d.landmarks[l].reason.empty()) << landmark_name(l);
  }
  // The face itself is there: its nose tip is found near the reference.
  const Reference ref = load_reference(kMediaPipe);
  const LandmarkPoint& tip = d.landmarks[Landmark::nose_tip];
  ASSERT_TRUE(tip.found) << tip.reason;
  EXPECT_LT((tip.position - *ref[Landmark::nose_tip]).norm() / ref.iod(), 0.08);
}

TEST(MediaPipeFace, EyeCornersOnACoarseMask) {
  // 468 vertices, the eyes closed over by triangles: only a few vertices at
  // each end of the opening fold sharply, and the short piece at the inner
  // corner is taller than wide. The outer corners were found on it, 25 %
  // IOD short of where they are.
  FACERIG_REQUIRE_HEAD(kMediaPipe);
  const Detection d = detect_landmarks(*load_head(kMediaPipe));
  const Reference ref = load_reference(kMediaPipe);
  for (Landmark l : {Landmark::eye_outer_L, Landmark::eye_outer_R, Landmark::eye_inner_L, Landmark::eye_inner_R}) {
    const LandmarkPoint& p = d.landmarks[l];
    ASSERT_TRUE(p.found) << landmark_name(l) << ": " << p.reason;
    EXPECT_LT((p.position - *ref[l]).norm() / ref.iod(), 0.06) << landmark_name(l);
  }
}

TEST(NoisyHeads, AreSearchedSmoothedAndKeepTheirEyeCorners) {
  // Noise of a fifth of ICT's median edge: per-edge bending made the dense
  // skin round the eyes fold everywhere, and the outer corners ran out
  // along the temple (8-18 % IOD on ICT identities). Searched on a smoothed
  // copy, the landmarks are put back on the input's own vertices.
  FACERIG_REQUIRE_HEAD(kIct);
  const Reference ref = load_reference(kIct);
  const Mesh clean = *load_head(kIct);
  EXPECT_EQ(detect_as_in_file(kIct).smoothing_rounds, 0);
  for (unsigned seed : {1u, 2u, 3u}) {
    const Mesh noisy = jittered(clean, 1e-3, seed);
    const Detection d = detect_landmarks(noisy);
    EXPECT_GT(d.smoothing_rounds, 0) << "seed " << seed << ": bending correlation " << d.bending_correlation;
    for (int i = 0; i < kGeometricCount; ++i) {
      const Landmark l = static_cast<Landmark>(i);
      const LandmarkPoint& p = d.landmarks[l];
      ASSERT_TRUE(p.found) << landmark_name(l) << ": " << p.reason;
      EXPECT_EQ(p.position, noisy.vertices.row(p.vertex).transpose()) << landmark_name(l) << ": not on the input";
      if (l == Landmark::eye_outer_L || l == Landmark::eye_outer_R)
        EXPECT_LT((p.position - *ref[l]).norm() / ref.iod(), 0.08) << landmark_name(l) << " seed " << seed;
    }
  }
}

TEST(MakeHumanHead, ANeckCutOnASlantIsNotTakenForTheNose) {
  // Seen from below, the slanted cut of the neck stands out of the surface
  // around it in every direction, nearly as far as the nose does from the
  // front. Noise of 0.03 % of the head's size (a fortieth of an edge) made
  // it win: the front came out 23 degrees down, the nose tip on the neck
  // and the eyes under the chin. A tip on an open edge is a rim.
  FACERIG_REQUIRE_HEAD(kMakeHuman);
  auto frame = [](const Mesh& m) {
    const Topology t = build_topology(m, default_weld_tolerance(m));
    return detect_frame(m, t, largest_part_mask(m, t), {});
  };
  const Mesh clean = *load_head(kMakeHuman);
  const HeadFrame as_modelled = frame(clean);
  for (unsigned seed : {1u, 2u, 3u}) {
    const HeadFrame f = frame(jittered(clean, 3e-4, seed));
    EXPECT_LT(angle_degrees(f.up, as_modelled.up), 5.0) << "seed " << seed << " up " << f.up.transpose();
    EXPECT_LT((f.nose - as_modelled.nose).norm(), 0.05 * as_modelled.width) << "seed " << seed << " nose " << f.nose.transpose();
  }
}

TEST(MediaPipeFace, MouthCornersUnderALittleNoise) {
  // The mask's closed lips fold least in the middle: jittered by 0.03 % of
  // its size (a hundredth of an edge), the mouth line came in two halves,
  // neither crossing the midline, and a fold under the nose that did was
  // taken for it: the corners 44-47 % IOD off (2 of these 20 seeds). One
  // vertex along this mask's lips is 8-12 % IOD.
  FACERIG_REQUIRE_HEAD(kMediaPipe);
  const Reference ref = load_reference(kMediaPipe);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Detection d = detect_landmarks(jittered(*load_head(kMediaPipe), 3e-4, seed));
    for (Landmark l : {Landmark::mouth_corner_L, Landmark::mouth_corner_R}) {
      const LandmarkPoint& p = d.landmarks[l];
      ASSERT_TRUE(p.found) << landmark_name(l) << ": " << p.reason;
      EXPECT_LT((p.position - *ref[l]).norm() / ref.iod(), 0.15) << landmark_name(l) << " seed " << seed;
    }
  }
}

TEST(Landmarks, NamesRoundTrip) {
  for (int i = 0; i < kLandmarkCount; ++i) {
    const Landmark l = static_cast<Landmark>(i);
    const auto back = landmark_from_name(landmark_name(l));
    ASSERT_TRUE(back.has_value()) << landmark_name(l);
    EXPECT_EQ(*back, l);
  }
  EXPECT_FALSE(landmark_from_name("nose").has_value());
  EXPECT_FALSE(landmark_from_name("").has_value());
  EXPECT_STREQ(landmark_name(Landmark::mouth_corner_L), "mouth_corner_L");
  EXPECT_STREQ(landmark_name(Landmark::lip_corner_R), "lip_corner_R");
}

}  // namespace
}  // namespace facerig
