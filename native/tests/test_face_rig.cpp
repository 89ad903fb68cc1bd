// The whole rig: evaluate, presets, the rig file, posed OBJ files, and the
// mirror rule for exactly symmetric heads. A ball stands in for a head.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facerig/face_rig.hpp"
#include "facerig/mirror_landmarks.hpp"
#include "facerig/obj_reader.hpp"
#include "facerig/obj_writer.hpp"
#include "facerig/presets.hpp"
#include "facerig/rig_json.hpp"
#include "test_ball_face.hpp"
#include "test_files.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

// Radius 8 ball, left +X, up +Y, front +Z, landmarks on its front (mirrored
// pairs), a small "lash" part lying on the skin over the left eye.
struct Ball {
  Mesh mesh;
  Landmarks l;
  HeadFrame f;
  int lash_first = 0;
};

Ball ball(double lean = 0.0) {
  Ball b;
  const Mesh head = icosphere(8.0, 4);
  const Mesh lash = icosphere(0.15, 1, on_ball(2.5, 2.2) * (8.1 / 8.0));
  b.lash_first = static_cast<int>(head.vertices.rows());
  b.mesh = combine(head, lash);
  b.f = ball_face_frame();
  b.l = ball_face_landmarks(lean);
  return b;
}

TEST(FaceRig, EvaluateIsSparseAdditiveAndDeterministic) {
  const Ball b = ball();
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f);
  EXPECT_EQ(rig.muscle_names().size(), 39u);
  EXPECT_EQ(rig.muscle_index("no_such_muscle"), -1);
  // Neutral is the rest pose, exactly.
  EXPECT_EQ(evaluate(rig, b.mesh.vertices, {}), b.mesh.vertices);
  // One muscle: rest + its field, and nothing else moves.
  Pose p;
  p.contractions.assign(rig.muscles.fields.size(), 0.0);
  const int k = rig.muscle_index("zygomatic_major_L");
  p.contractions[static_cast<size_t>(k)] = 0.5;
  const Points x = evaluate(rig, b.mesh.vertices, p);
  Points expected = b.mesh.vertices;
  const MuscleField& f = rig.muscles.fields[static_cast<size_t>(k)];
  for (size_t i = 0; i < f.vertices.size(); ++i) expected.row(f.vertices[i]) += 0.5 * f.displacement[i].transpose();
  // (the lash follows its skin; it is not in the field)
  for (size_t i = 0; i < rig.followers.vertices.size(); ++i)
    expected.row(rig.followers.vertices[i]) += expected.row(rig.followers.anchors[i]) - b.mesh.vertices.row(rig.followers.anchors[i]);
  EXPECT_TRUE(x.isApprox(expected, 1e-12));
  EXPECT_EQ(evaluate(rig, b.mesh.vertices, p), x);
  // The jaw through evaluate is the jaw's own turn.
  Pose open;
  open.jaw = 0.2;
  EXPECT_TRUE(evaluate(rig, b.mesh.vertices, open).isApprox(pose_jaw(b.mesh.vertices, rig.jaw, 0.2), 1e-12));
  // The wrong mesh is refused.
  EXPECT_THROW(evaluate(rig, b.mesh.vertices.topRows(10), p), InputError);
}

TEST(FaceRig, OnACoarseMeshMusclesShorterThanItsTrianglesKeepTheirLength) {
  // A low-poly head (edges of a third of the face's width here): both ends
  // of a short muscle can lie nearest the same skin vertex. Snapped there,
  // the muscle had no length and the whole rig failed to build.
  const Mesh coarse = icosphere(8.0, 1);
  const FaceRig rig = build_face_rig(coarse, ball_face_landmarks(), ball_face_frame());
  EXPECT_EQ(rig.muscle_names().size(), 39u);
  for (const LinearMuscle& m : rig.muscles.muscles.linear)
    EXPECT_GT((m.insertion - m.origin).norm(), 0.01 * ball_face_frame().width) << m.name;
}

TEST(FaceRig, SeparatePartsOnTheSkinFollowIt) {
  const Ball b = ball();
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f);
  ASSERT_FALSE(rig.followers.vertices.empty());
  for (int v : rig.followers.vertices) EXPECT_GE(v, b.lash_first);
  Pose p;
  add_control(p, rig, "frontalis_outer_L", 1.0);
  const Points x = evaluate(rig, b.mesh.vertices, p);
  const int lash = rig.followers.vertices.front(), anchor = rig.followers.anchors.front();
  EXPECT_TRUE((x.row(lash) - b.mesh.vertices.row(lash)).isApprox(x.row(anchor) - b.mesh.vertices.row(anchor)));
}

// An expression whose muscles fold the ball's skin together though none
// does alone (two of them at full strength, the zygomatic major at twice).
const char* kGrin = R"({"presets": {"grin": {"zygomatic_major": 2, "orbicularis_oculi": 1, "buccinator": 1,
    "jaw": 10, "blink": 1}}})";

Pose muscles_only(const FaceRig& rig, const Preset& p) {
  Pose pose = preset_pose(rig, p);
  pose.jaw = pose.blink_L = pose.blink_R = 0;
  return pose;
}

TEST(FaceRig, MusclesAreMadeToPoseTheExpressionsGivenWithoutFolds) {
  const Ball b = ball();
  const FaceRig plain = build_face_rig(b.mesh, b.l, b.f);
  RigOptions o;
  o.expressions = parse_presets(kGrin);
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f, o);
  // The expression's muscles by their own names, and its blinks and jaw
  // (which move their skin after them).
  ASSERT_EQ(rig.muscles.together.size(), 1u);
  std::map<std::string, double> together(rig.muscles.together[0].controls.begin(), rig.muscles.together[0].controls.end());
  EXPECT_EQ(together, (std::map<std::string, double>{{"zygomatic_major_L", 2}, {"zygomatic_major_R", 2},
                                                     {"orbicularis_oculi_L", 1}, {"orbicularis_oculi_R", 1},
                                                     {"buccinator_L", 1}, {"buccinator_R", 1}, {"jaw", 10},
                                                     {"blink_L", 1}, {"blink_R", 1}}));
  const Preset& grin = o.expressions[0];
  ASSERT_GT(turned_over_count(b.mesh, evaluate(plain, b.mesh.vertices, muscles_only(plain, grin))), 0);
  EXPECT_EQ(turned_over_count(b.mesh, evaluate(rig, b.mesh.vertices, muscles_only(rig, grin))), 0);
  // The muscle it contracts most stays as it was; the others gave way.
  auto field = [](const FaceRig& r, const char* name) { return r.muscles.fields[static_cast<size_t>(r.muscle_index(name))]; };
  EXPECT_EQ(field(rig, "zygomatic_major_L").displacement, field(plain, "zygomatic_major_L").displacement);
  EXPECT_EQ(field(rig, "zygomatic_major_R").displacement, field(plain, "zygomatic_major_R").displacement);
  bool eased = false;
  for (const char* name : {"orbicularis_oculi_L", "orbicularis_oculi_R", "buccinator_L", "buccinator_R"})
    eased |= field(rig, name).displacement != field(plain, name).displacement;
  EXPECT_TRUE(eased);
}

TEST(FaceRig, MusclesAnExpressionContractsMostGiveWayWhereTheyFoldTheSkinAmongThemselves) {
  // Two bellies side by side, held (the most contracted), with a helper:
  // easing the helper alone cannot mend what the two fold together.
  const Ball b = ball();
  const FaceRig plain = build_face_rig(b.mesh, b.l, b.f);
  RigOptions o;
  o.expressions = parse_presets(R"({"presets": {"lift": {"frontalis_inner_L": 8, "frontalis_major_L": 8,
      "frontalis_secondary_L": 0.5}}})");
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f, o);
  const Preset& lift = o.expressions[0];
  Preset held = lift;
  held.controls.pop_back();
  ASSERT_GT(turned_over_count(b.mesh, evaluate(plain, b.mesh.vertices, preset_pose(plain, held))), 0);
  EXPECT_EQ(turned_over_count(b.mesh, evaluate(rig, b.mesh.vertices, preset_pose(rig, lift))), 0);
}

TEST(Presets, ParseAndControlsByName) {
  const Ball b = ball();
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f);
  const auto presets = parse_presets(R"({"presets": {"grin": {"about": "both corners", "zygomatic_major": 0.5,
      "jaw": 10, "blink_L": 1}, "empty": {}}})");
  ASSERT_EQ(presets.size(), 2u);
  EXPECT_EQ(presets[0].about, "both corners");
  ASSERT_NE(find_preset(presets, "grin"), nullptr);
  EXPECT_EQ(find_preset(presets, "frown"), nullptr);
  const Pose p = preset_pose(rig, presets[0], 2.0);
  EXPECT_DOUBLE_EQ(p.contractions[static_cast<size_t>(rig.muscle_index("zygomatic_major_L"))], 1.0);
  EXPECT_DOUBLE_EQ(p.contractions[static_cast<size_t>(rig.muscle_index("zygomatic_major_R"))], 1.0);
  EXPECT_NEAR(p.jaw, 20 * M_PI / 180, 1e-12);
  EXPECT_DOUBLE_EQ(p.blink_L, 2.0);
  EXPECT_DOUBLE_EQ(p.blink_R, 0.0);
  Pose q;
  EXPECT_THROW(add_control(q, rig, "zygomatic", 1.0), InputError);
  EXPECT_THROW(parse_presets("not json"), InputError);
  EXPECT_THROW(parse_presets(R"({"smile": {}})"), InputError);
  EXPECT_THROW(parse_presets(R"({"presets": {"smile": {"risorius": "lots"}}})"), InputError);
}

TEST(Presets, TheShippedTablesUseOnlyControlsTheRigHas) {
  const Ball b = ball();
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f);
  for (const char* file : {"presets.json", "arkit.json"}) {
    const auto presets = load_presets(std::string(FACERIG_SOURCE_DIR) + "/native/data/" + file);
    EXPECT_GT(presets.size(), 20u) << file;
    for (const Preset& p : presets) EXPECT_NO_THROW(preset_pose(rig, p)) << file << ": " << p.name;
  }
  const auto presets = load_presets(std::string(FACERIG_SOURCE_DIR) + "/native/data/presets.json");
  for (const char* name : {"neutral", "smile", "surprise", "anger", "fear", "sadness", "disgust", "confusion", "blink",
                           "blink_L", "blink_R", "mouth_open", "viseme_A", "viseme_E", "viseme_I", "viseme_O",
                           "viseme_U", "viseme_MBP", "viseme_FV", "viseme_L", "viseme_TH", "viseme_rest"})
    EXPECT_NE(find_preset(presets, name), nullptr) << name;
  EXPECT_EQ(load_presets(std::string(FACERIG_SOURCE_DIR) + "/native/data/arkit.json").size(), 52u);
}

// The share of a field's motion that goes across the ball's skin (radially).
double across_the_ball(const MuscleField& f, const Points& rest) {
  double across = 0, all = 0;
  for (size_t i = 0; i < f.vertices.size(); ++i) {
    const Vec3 n = rest.row(f.vertices[i]).transpose().normalized();
    across += std::abs(f.displacement[i].dot(n));
    all += f.displacement[i].norm();
  }
  return across / all;
}

const MuscleField& field_named(const FaceRig& rig, const std::string& name) {
  for (const MuscleField& f : rig.muscles.fields)
    if (f.name == name) return f;
  throw std::runtime_error("no field " + name);
}

TEST(FaceRig, TheFrontalisAndTheBrowDepressorPullAlongTheForeheadNotIntoIt) {
  const Ball b = ball();
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f);
  // The same muscles pulling straight at their origins, as a rig file
  // written before muscles pulled along the skin has them.
  auto straight = nlohmann::json::parse(rig_to_json(rig));
  for (auto& m : straight["muscles"]) m.erase("along_skin");
  const FaceRig waters = rig_from_json(straight.dump(), b.mesh);
  for (const char* name : {"frontalis_inner_L", "frontalis_outer_R", "frontalis_secondary_L", "depressor_supercilii_L"}) {
    const double bent = across_the_ball(field_named(rig, name), b.mesh.vertices);
    const double chord = across_the_ball(field_named(waters, name), b.mesh.vertices);
    EXPECT_GT(chord, 0.1) << name;  // the chord to the origin dives into the ball
    EXPECT_LT(bent, 0.7 * chord) << name;
  }
  // Muscles that do not slide over the skull pull as Waters' do.
  EXPECT_EQ(field_named(rig, "zygomatic_major_L").displacement, field_named(waters, "zygomatic_major_L").displacement);
  // A sliding muscle of another scale (the depressor at a quarter of its
  // length) takes the skin's normals at its own, and leaves the frontalis'
  // at theirs: the frontalis pulls the same whether or not it slides too.
  auto with_short = nlohmann::json::parse(rig_to_json(rig));
  for (const auto& m : nlohmann::json(with_short["muscles"]))
    if (m["name"] == "depressor_supercilii_L") {
      auto shorter = m;
      shorter["name"] = "short_depressor_L";
      for (int k = 0; k < 3; ++k)
        shorter["insertion"][k] = 0.75 * m["origin"][k].get<double>() + 0.25 * m["insertion"][k].get<double>();
      for (const char* radius : {"falloff_start", "falloff_end"}) shorter[radius] = 0.25 * m[radius].get<double>();
      with_short["muscles"].push_back(shorter);
    }
  const FaceRig both = rig_from_json(with_short.dump(), b.mesh);
  ASSERT_GE(both.muscle_index("short_depressor_L"), 0);
  EXPECT_EQ(field_named(both, "frontalis_inner_L").displacement, field_named(rig, "frontalis_inner_L").displacement);
}

TEST(RigJson, RoundTripPosesTheSame) {
  const Ball b = ball();
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f);
  const FaceRig back = rig_from_json(rig_to_json(rig), b.mesh);
  EXPECT_EQ(back.muscle_names(), rig.muscle_names());
  Pose p;
  add_control(p, rig, "zygomatic_major", 0.7);
  add_control(p, rig, "orbicularis_oris", 0.4);
  add_control(p, rig, "jaw", 12);
  add_control(p, rig, "blink", 1);
  EXPECT_TRUE(evaluate(back, b.mesh.vertices, p).isApprox(evaluate(rig, b.mesh.vertices, p), 1e-9));
  add_control(p, rig, "frontalis_inner", 0.8);  // (a muscle that pulls along the skin)
  add_control(p, rig, "levator_labii_superioris", 0.6);  // (one bound at the slit, fading out past it)
  EXPECT_TRUE(evaluate(back, b.mesh.vertices, p).isApprox(evaluate(rig, b.mesh.vertices, p), 1e-9));
  // A rig written before the pull faded out past a bound reads as one that cuts off there.
  auto cut = nlohmann::json::parse(rig_to_json(rig));
  int bands = 0;
  for (auto& m : cut["muscles"])
    if (m.contains("bound")) bands += static_cast<int>(m["bound"].erase("band"));
  EXPECT_GT(bands, 0);
  for (const LinearMuscle& m : rig_from_json(cut.dump(), b.mesh).muscles.muscles.linear) EXPECT_EQ(m.bound_band, 0) << m.name;
  Pose pucker;  // (a sphincter that pushes the lips forwards)
  add_control(pucker, rig, "orbicularis_oris_peripheral", 1);
  const Points pursed = evaluate(rig, b.mesh.vertices, pucker);
  EXPECT_TRUE(evaluate(back, b.mesh.vertices, pucker).isApprox(pursed, 1e-9));
  // A rig written before sphincters pushed reads as one whose pull stays in its plane.
  auto flat = nlohmann::json::parse(rig_to_json(rig));
  for (auto& m : flat["muscles"]) m.erase("protrusion");
  const Points in_plane = evaluate(rig_from_json(flat.dump(), b.mesh), b.mesh.vertices, pucker);
  EXPECT_GT(((pursed - b.mesh.vertices) * b.f.front).maxCoeff(), ((in_plane - b.mesh.vertices) * b.f.front).maxCoeff());
  Pose wide;  // (a blink below 0 widens by the lids' own turns)
  add_control(wide, rig, "blink", -0.25);
  EXPECT_TRUE(evaluate(back, b.mesh.vertices, wide).isApprox(evaluate(rig, b.mesh.vertices, wide), 1e-9));
  EXPECT_THROW(rig_from_json(rig_to_json(rig), icosphere(1.0, 1)), InputError);
  // A rig written before the lids slid along the axis reads with no slides.
  auto old = nlohmann::json::parse(rig_to_json(rig));
  for (const char* side : {"L", "R"}) old["eyelids"][side].erase("slide");
  const FaceRig before = rig_from_json(old.dump(), b.mesh);
  EXPECT_EQ(before.eyelids.left.slide, std::vector<double>(rig.eyelids.left.vertices.size(), 0.0));
  // One written before the lids widened by turns of their own widens by the full blink's.
  for (const char* side : {"L", "R"}) old["eyelids"][side].erase("widen_turn_radians");
  EXPECT_TRUE(rig_from_json(old.dump(), b.mesh).eyelids.left.widen_turn.empty());
  EXPECT_THROW(rig_from_json("{}", b.mesh), InputError);
  EXPECT_THROW(rig_from_json("{", b.mesh), InputError);
}

TEST(RigJson, ARigMadeForExpressionsReadsBackWithTheSameFields) {
  const Ball b = ball();
  RigOptions o;
  o.expressions = parse_presets(kGrin);
  const FaceRig rig = build_face_rig(b.mesh, b.l, b.f, o);
  const FaceRig back = rig_from_json(rig_to_json(rig), b.mesh);
  ASSERT_EQ(back.muscles.together.size(), 1u);
  EXPECT_EQ(back.muscles.together[0].name, "grin");
  EXPECT_EQ(back.muscles.together[0].controls, rig.muscles.together[0].controls);
  ASSERT_EQ(back.muscles.fields.size(), rig.muscles.fields.size());
  for (size_t m = 0; m < rig.muscles.fields.size(); ++m)
    EXPECT_EQ(back.muscles.fields[m].displacement, rig.muscles.fields[m].displacement) << rig.muscles.fields[m].name;
  // A rig written before expressions were unfolded together reads with none.
  auto old = nlohmann::json::parse(rig_to_json(rig));
  old.erase("muscles_together");
  EXPECT_TRUE(rig_from_json(old.dump(), b.mesh).muscles.together.empty());
  old["muscles_together"] = {{{"expression", "grin"}, {"muscles", {"zygomatic_major_L"}}}};
  EXPECT_THROW(rig_from_json(old.dump(), b.mesh), InputError);
}

TEST(ObjWriter, ReplacesPositionsKeepsTheRest) {
  TempDir dir;
  const std::string in = (dir.path() / "in.obj").string(), out = (dir.path() / "sub" / "out.obj").string();
  std::filesystem::create_directories(dir.path() / "sub");
  std::ofstream(dir.path() / "in.mtl") << "newmtl m\nmap_Kd -bm 1 skin.png\n";
  std::ofstream(in) << "mtllib in.mtl\nv 0 0 0\nv 1 0 0 0.5 0.5 0.5\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m\n"
                       "f 1/1 2/2 3/3\n";
  Points moved(3, 3);
  moved << 0, 0, 1, 1, 0, 1, 0, 1, 1;
  write_obj_with_positions(in, moved, out);
  std::ifstream f(out);
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_NE(text.str().find("mtllib out.mtl"), std::string::npos);
  std::ifstream mtl(dir.path() / "sub" / "out.mtl");
  std::stringstream materials;
  materials << mtl.rdbuf();
  EXPECT_NE(materials.str().find("map_Kd -bm 1 ../skin.png"), std::string::npos);
  EXPECT_NE(text.str().find("v 1 0 1 0.5 0.5 0.5"), std::string::npos);
  EXPECT_NE(text.str().find("f 1/1 2/2 3/3"), std::string::npos);
  EXPECT_TRUE(read_obj(out).vertices.isApprox(moved));
  EXPECT_THROW(write_obj_with_positions(in, moved.topRows(2), out), InputError);
}

TEST(MirrorLandmarks, ASymmetricMeshGetsMirroredLandmarks) {
  const Ball b = ball(0.3);  // the left landmarks sit 0.3 too far out
  const Topology topo = build_topology(b.mesh, 1e-9);
  const std::vector<char> skin = largest_part_mask(b.mesh, topo);
  const double edge = median_edge_length(b.mesh, topo, skin);
  const ExactMirror m = exact_mirror(b.mesh, topo, skin, b.f, edge);
  ASSERT_TRUE(m.found);
  EXPECT_NEAR(std::abs(m.normal.x()), 1.0, 1e-6);
  const Landmarks l = mirror_averaged(b.l, m);
  const Vec3 a = l[Landmark::mouth_corner_L].position, c = l[Landmark::mouth_corner_R].position;
  EXPECT_NEAR(a.x(), -c.x(), 1e-6);
  EXPECT_NEAR(a.x(), b.l[Landmark::mouth_corner_L].position.x() - 0.15, 1e-6);
  // An uneven mesh is left alone.
  Mesh lumpy = b.mesh;
  for (Eigen::Index v = 0; v < lumpy.vertices.rows(); ++v)
    if (lumpy.vertices(v, 0) > 0) lumpy.vertices.row(v) *= 1.0 + 0.02 * std::sin(7 * lumpy.vertices(v, 1));
  EXPECT_FALSE(exact_mirror(lumpy, topo, skin, b.f, edge).found);
}

TEST(MirrorLandmarks, AnEyeFoundAsOnePointTakesTheOtherEyesCornersMirrored) {
  const Ball b = ball();
  Landmarks l = b.l;
  l[Landmark::eye_outer_L] = l[Landmark::eye_inner_L];  // both corners on one vertex
  std::vector<std::string> notes;
  const Landmarks whole = with_eye_corners(l, b.f, notes);
  ASSERT_EQ(notes.size(), 1u);
  for (const auto& [left, right] : {std::pair{Landmark::eye_inner_L, Landmark::eye_inner_R},
                                    std::pair{Landmark::eye_outer_L, Landmark::eye_outer_R}}) {
    ASSERT_TRUE(whole[left].found);
    EXPECT_EQ(whole[left].reason, "estimated");
    const Vec3 p = b.f.local(whole[left].position), q = b.f.local(l[right].position);
    EXPECT_NEAR(p.x(), -q.x(), 1e-9);
    EXPECT_NEAR(p.y(), q.y(), 1e-9);
    EXPECT_NEAR(p.z(), q.z(), 1e-9);
  }
  // The rig is made so (before, the sphincter round that eye had no width
  // and there was no rig), and says why.
  const FaceRig rig = build_face_rig(b.mesh, l, b.f, RigOptions{});
  EXPECT_FALSE(rig.muscles.fields.empty());
  EXPECT_TRUE(std::any_of(rig.notes.begin(), rig.notes.end(),
                          [](const std::string& n) { return n.find("mirrored from the right eye") != std::string::npos; }));
  // Both eyes whole, or both broken: nothing to mirror from.
  notes.clear();
  EXPECT_EQ(with_eye_corners(b.l, b.f, notes)[Landmark::eye_outer_L].position, b.l[Landmark::eye_outer_L].position);
  l[Landmark::eye_outer_R] = LandmarkPoint{};
  const Landmarks none = with_eye_corners(l, b.f, notes);
  EXPECT_TRUE(notes.empty());
  EXPECT_FALSE(none[Landmark::eye_outer_R].found);
}

}  // namespace
}  // namespace facerig::testing
