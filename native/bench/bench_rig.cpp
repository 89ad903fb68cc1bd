// Benchmarks of the rig: building it from landmarks (muscle fields, jaw,
// eyelids, followers) and posing it with evaluate, on the Lee Perry-Smith
// scan (8.8k vertices) and the ICT head (26.7k). Landmarks are detected once,
// outside the timed loop. Targets (issue 4): build <= 10 ms on the scan;
// evaluate >= 2000 poses/s on the scan, >= 1000 on ICT, one core.
#include <benchmark/benchmark.h>

#include "bench_heads.hpp"
#include "facerig/face_rig.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/presets.hpp"

namespace facerig {
namespace {

struct Prepared {
  const Mesh* mesh = nullptr;
  Detection detection;
  FaceRig rig;
};

const Prepared* prepared(const std::string& relative) {
  static std::map<std::string, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[relative];
  if (!slot) {
    slot = std::make_unique<Prepared>();
    slot->mesh = load(relative);
    if (slot->mesh) {
      slot->detection = detect_landmarks(*slot->mesh, {}, load_material_textures(*slot->mesh));
      slot->rig = build_face_rig(*slot->mesh, slot->detection.landmarks, slot->detection.analysis.frame);
    }
  }
  return slot->mesh ? slot.get() : nullptr;
}

void build_on(benchmark::State& state, const std::string& head) {
  const Prepared* p = prepared(head);
  if (!require(state, p ? p->mesh : nullptr, head)) return;
  for (auto _ : state)
    benchmark::DoNotOptimize(build_face_rig(*p->mesh, p->detection.landmarks, p->detection.analysis.frame));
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
void BM_Scan_Evaluate(benchmark::State& state) { evaluate_on(state, kScan); }
BENCHMARK(BM_Scan_Evaluate)->Unit(benchmark::kMicrosecond);
void BM_Ict_Evaluate(benchmark::State& state) { evaluate_on(state, kIct); }
BENCHMARK(BM_Ict_Evaluate)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace facerig
