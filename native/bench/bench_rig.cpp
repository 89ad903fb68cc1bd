// Benchmarks of the rig: building it from landmarks (muscle fields, jaw,
// eyelids, followers) and posing it with evaluate, on the Lee Perry-Smith
// scan (8.8k vertices) and the ICT head (26.7k). Landmarks are detected once,
// outside the timed loop; the rig is made to pose the shipped presets without
// folds, as the CLI makes it (WithArkit: and the ARKit shapes, as the add-on
// makes it when it keys them, its default). Targets (issue 4): build <= 10 ms on the scan;
// evaluate >= 2000 poses/s on the scan, >= 1000 on ICT, one core.
#include <benchmark/benchmark.h>

#include "../tests/test_meshes.hpp"
#include "bench_heads.hpp"
#include "facerig/face_rig.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/presets.hpp"

namespace facerig {
namespace {

RigOptions shipped_options(bool arkit = false) {
  const std::string data = std::string(FACERIG_SOURCE_DIR) + "/native/data/";
  std::vector<std::string> tables{data + "presets.json"};
  if (arkit) tables.push_back(data + "arkit.json");
  RigOptions o;
  o.expressions = load_presets(tables);
  return o;
}

struct Prepared {
  const Mesh* mesh = nullptr;
  std::unique_ptr<Mesh> noisy;  // the head with noise, when asked for
  Detection detection;
  FaceRig rig;
};

// The head (with Gaussian noise of `noise` of its size, seed 1, when it is
// not 0), its detection and its rig.
const Prepared* prepared(const std::string& relative, double noise = 0) {
  static std::map<std::pair<std::string, double>, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[{relative, noise}];
  if (!slot) {
    slot = std::make_unique<Prepared>();
    slot->mesh = load(relative);
    if (slot->mesh && noise > 0) {
      slot->noisy = std::make_unique<Mesh>(testing::jittered(*slot->mesh, noise, 1));
      slot->mesh = slot->noisy.get();
    }
    if (slot->mesh) {
      slot->detection = detect_landmarks(*slot->mesh, {}, load_material_textures(*slot->mesh));
      slot->rig = build_face_rig(*slot->mesh, slot->detection, shipped_options());
    }
  }
  return slot->mesh ? slot.get() : nullptr;
}

void build_on(benchmark::State& state, const std::string& head, double noise = 0, bool arkit = false) {
  const Prepared* p = prepared(head, noise);
  if (!require(state, p ? p->mesh : nullptr, head)) return;
  const RigOptions options = shipped_options(arkit);
  for (auto _ : state)
    benchmark::DoNotOptimize(build_face_rig(*p->mesh, p->detection, options));
}

// A busy pose: the smile preset with the jaw half open and both eyes half
// closed, so every kind of control is evaluated.
void evaluate_on(benchmark::State& state, const std::string& head) {
  const Prepared* p = prepared(head);
  if (!require(state, p ? p->mesh : nullptr, head)) return;
  const auto presets = load_presets(std::string(FACERIG_SOURCE_DIR) + "/native/data/presets.json");
  Pose pose = preset_pose(p->rig, *find_preset(presets, "smile"));
  pose.jaw = 0.15;
  pose.blink_L = pose.blink_R = 0.5;
  for (auto _ : state) benchmark::DoNotOptimize(evaluate(p->rig, p->mesh->vertices, pose));
  state.counters["poses/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Scan_BuildRig(benchmark::State& state) { build_on(state, kScan); }
BENCHMARK(BM_Scan_BuildRig)->Unit(benchmark::kMillisecond);
void BM_Ict_BuildRig(benchmark::State& state) { build_on(state, kIct); }
BENCHMARK(BM_Ict_BuildRig)->Unit(benchmark::kMillisecond);
void BM_Scan_BuildRigWithArkit(benchmark::State& state) { build_on(state, kScan, 0, true); }
BENCHMARK(BM_Scan_BuildRigWithArkit)->Unit(benchmark::kMillisecond);
void BM_Ict_BuildRigWithArkit(benchmark::State& state) { build_on(state, kIct, 0, true); }
BENCHMARK(BM_Ict_BuildRigWithArkit)->Unit(benchmark::kMillisecond);
// ICT neutral with noise of a twentieth of its median edge (3e-4 of its
// size): the eye openings are found on a copy smoothed by 10 rounds.
void BM_IctNoisy_BuildRig(benchmark::State& state) { build_on(state, kIct, 3e-4); }
BENCHMARK(BM_IctNoisy_BuildRig)->Unit(benchmark::kMillisecond);
void BM_Scan_Evaluate(benchmark::State& state) { evaluate_on(state, kScan); }
BENCHMARK(BM_Scan_Evaluate)->Unit(benchmark::kMicrosecond);
void BM_Ict_Evaluate(benchmark::State& state) { evaluate_on(state, kIct); }
BENCHMARK(BM_Ict_Evaluate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace facerig
