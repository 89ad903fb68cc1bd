// Writes the binary seeds of fuzz_detect and fuzz_rig (the OBJ seeds are
// plain text, kept by hand) into <folder>/<target>/, and says what the core
// makes of each, so one can see how deep a seed takes the fuzzer:
//
//   build-fuzz/bin/make_fuzz_corpus native/fuzz/corpus
//
// The seeds are built in code (no copies of ../shared heads): a ball with
// landmarks on it (the rig tests' stand-in for a head) and a ball with a
// nose, eye pits and a mouth groove pressed in (the detector finds its eye
// and mouth corners and nose, so the fuzzer starts past the frame and the
// "not a face" refusal, into the colour search and the rig).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_arrays.hpp"
#include "test_ball_face.hpp"
#include "test_meshes.hpp"

namespace {

using namespace facerig;
namespace fs = std::filesystem;

double bump(const Vec3& p, const Vec3& centre, double radius) {
  return std::exp(-(p - centre).squaredNorm() / (radius * radius));
}

// A unit ball, +Y up, +Z front, the subject's left +X: a nose pulled out, eye
// pits and a mouth groove pushed in, mirror-symmetric in x.
Mesh face_ball() {
  Mesh m = testing::icosphere(1.0, 3);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) {
    const Vec3 p = testing::vertex(m, i);
    double r = 1.0 + 0.35 * bump(p, {0, 0, 1}, 0.18);
    // Eye pits twice as wide as tall, a mouth groove 2.5 times as wide as the pits.
    for (double side : {-1.0, 1.0}) r -= 0.12 * bump(Vec3(p.x(), 1.8 * p.y(), p.z()), {0.35 * side, 0.54, 0.88}, 0.1);
    r -= 0.08 * bump(Vec3(0.4 * p.x(), p.y(), p.z()), {0, -0.45, 0.89}, 0.06);
    m.vertices.row(i) = (r * p).transpose();
  }
  // Lips reddish, the rest skin-coloured, for the colour searches.
  m.vertex_colours.resize(m.vertices.rows(), 3);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) {
    const Vec3 p = testing::vertex(m, i).normalized();
    const bool lip = std::abs(p.y() + 0.45) < 0.08 && std::abs(p.x()) < 0.3 && p.z() > 0;
    m.vertex_colours.row(i) = lip ? Eigen::RowVector3d(0.7, 0.3, 0.3) : Eigen::RowVector3d(0.85, 0.65, 0.55);
  }
  return m;
}

// The rig tests' face on a ball (test_ball_face.hpp).
fuzz::RigInputs ball_landmarks() {
  fuzz::RigInputs r;
  r.frame = testing::ball_face_frame();
  r.landmarks = testing::ball_face_landmarks();
  return r;
}

Pose some_pose() {
  Pose p;
  p.contractions.assign(34, 0.0);
  p.contractions[0] = 0.5;
  p.contractions[5] = 1.0;
  p.jaw = 0.2;
  p.blink_L = 1.0;
  p.blink_R = 0.5;
  return p;
}

void save(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
  std::printf("%-40s %6zu bytes", file.string().c_str(), bytes.size());
}

// What detection makes of a seed (decoded back, as the fuzzer sees it).
void say_detect(const std::string& bytes) {
  fuzz::Bytes in(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  const Mesh m = fuzz::decode_mesh(in);
  try {
    const Detection d = detect_landmarks(m, fuzz::decode_detect_options(in));
    int found = 0;
    for (const auto& p : d.landmarks.points) found += p.found;
    std::printf("  detected %d landmarks\n", found);
  } catch (const InputError& e) {
    std::printf("  refused: %s\n", e.what());
  }
}

void say_rig(const std::string& bytes) {
  fuzz::Bytes in(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  const Mesh m = fuzz::decode_mesh(in);
  const fuzz::RigInputs r = fuzz::decode_rig_inputs(in, m);
  try {
    const FaceRig rig = build_face_rig(m, r.landmarks, r.frame);
    evaluate(rig, m.vertices, fuzz::decode_pose(in, rig.muscles.fields.size()));
    std::printf("  rigged: %zu muscles, %zu jaw vertices\n", rig.muscles.fields.size(), rig.jaw.vertices.size());
  } catch (const InputError& e) {
    std::printf("  refused: %s\n", e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_FOLDER (native/fuzz/corpus)\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  const DetectOptions plain;
  DetectOptions hinted;
  hinted.frame.up_hint = Vec3::UnitY();
  hinted.frame.front_hint = Vec3::UnitZ();

  const Mesh sphere = testing::icosphere(1.0, 2), face = face_ball();
  const std::pair<const char*, std::string> detect_seeds[] = {
      {"sphere", fuzz::encode_mesh(sphere, false) + fuzz::encode_detect_options(plain)},
      {"face_ball", fuzz::encode_mesh(face, false) + fuzz::encode_detect_options(plain)},
      {"face_ball_coloured", fuzz::encode_mesh(face, true) + fuzz::encode_detect_options(plain)},
      {"sphere_hinted", fuzz::encode_mesh(sphere, false) + fuzz::encode_detect_options(hinted)},
  };
  for (const auto& [name, bytes] : detect_seeds) {
    save(root / "fuzz_detect" / name, bytes);
    say_detect(bytes);
  }

  const Mesh ball = testing::combine(testing::icosphere(8.0, 2),
                                     testing::icosphere(0.15, 1, testing::on_ball(2.5, 2.2) * (8.1 / 8.0)));
  const fuzz::RigInputs on_ball_inputs = ball_landmarks();
  const std::string rig_bytes = fuzz::encode_mesh(ball, false) + fuzz::encode_rig_inputs(on_ball_inputs, ball) +
                                fuzz::encode_pose(some_pose());
  save(root / "fuzz_rig" / "ball", rig_bytes);
  say_rig(rig_bytes);
  // The add-on's path: the landmarks and frame of a detection.
  const Detection d = detect_landmarks(face);
  const fuzz::RigInputs detected{d.landmarks, d.analysis.frame};
  const std::string face_bytes =
      fuzz::encode_mesh(face, false) + fuzz::encode_rig_inputs(detected, face) + fuzz::encode_pose(some_pose());
  save(root / "fuzz_rig" / "face_ball_detected", face_bytes);
  say_rig(face_bytes);
  return 0;
}
