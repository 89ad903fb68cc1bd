// Benchmarks of the detector: each stage on the Lee Perry-Smith scan (8.8k
// vertices; the texture stage with its 1024 x 1024 photo texture), the whole
// detector on the scan (without and with colour) and on the ICT head (26.7k), and
// a scaling series of the scan subdivided 1-to-4 up to ~2.2M vertices, and the
// scan subdivided to 1.27M vertices (the million-vertex head).
// Meshes come from ../shared/data beside the source tree; without it every
// benchmark is skipped with an error.
//
//   build-tests/bin/facerig_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "facerig/frame.hpp"
#include "facerig/geometry.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/obj_reader.hpp"
#include "facerig/texture_landmarks.hpp"
#include "facerig/topology.hpp"
#include "../tests/test_meshes.hpp"
#include "bench_heads.hpp"

namespace {

using namespace facerig;

// The key of edge ab, either way round.
uint64_t edge_key(int a, int b) { return (uint64_t(std::min(a, b)) << 32) | uint32_t(std::max(a, b)); }

// The input's vertices followed by the added ones.
Points with_added(const Points& vertices, const std::vector<Vec3>& added) {
  const Eigen::Index V = vertices.rows();
  Points out(V + Eigen::Index(added.size()), 3);
  out.topRows(V) = vertices;
  for (size_t i = 0; i < added.size(); ++i) out.row(V + Eigen::Index(i)) = added[i].transpose();
  return out;
}

// Midpoint subdivision, 1 triangle -> 4, positions only (UVs and materials
// dropped). Each edge gets one new vertex shared by both its triangles, so
// V' = V + E (about 4 V on a closed surface) and T' = 4 T.
Mesh subdivide(const Mesh& in) {
  const Eigen::Index V = in.vertices.rows(), T = in.triangles.rows();
  std::unordered_map<uint64_t, int> midpoint;
  midpoint.reserve(static_cast<size_t>(3 * T / 2 + 16));
  std::vector<Vec3> added;
  added.reserve(static_cast<size_t>(3 * T / 2 + 16));
  auto mid = [&](int a, int b) {
    auto [it, fresh] = midpoint.try_emplace(edge_key(a, b), static_cast<int>(V + Eigen::Index(added.size())));
    if (fresh) added.push_back(0.5 * (in.vertices.row(a) + in.vertices.row(b)).transpose());
    return it->second;
  };
  Mesh out;
  out.triangles.resize(4 * T, 3);
  for (Eigen::Index t = 0; t < T; ++t) {
    const int a = in.triangles(t, 0), b = in.triangles(t, 1), c = in.triangles(t, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.triangles.row(4 * t + 0) << a, ab, ca;
    out.triangles.row(4 * t + 1) << b, bc, ab;
    out.triangles.row(4 * t + 2) << c, ca, bc;
    out.triangles.row(4 * t + 3) << ab, bc, ca;
  }
  out.vertices = with_added(in.vertices, added);
  return out;
}

// Each triangle into 9 (edges in thirds, one point inside), so that with two
// 1-to-4 steps after it the scan has 1.27M vertices: the nearest to a million
// that its subdivisions reach from above.
Mesh subdivide_in_thirds(const Mesh& in) {
  const Eigen::Index V = in.vertices.rows(), T = in.triangles.rows();
  std::unordered_map<uint64_t, int> first_third;  // edge (lo, hi) -> its point 1/3 from lo; 2/3 is the next index
  std::vector<Vec3> added;
  auto point = [&](const Vec3& p) {
    added.push_back(p);
    return static_cast<int>(V + Eigen::Index(added.size()) - 1);
  };
  // The point k/3 (k = 1, 2) of the way from a to b.
  auto third = [&](int a, int b, int k) {
    const int lo = std::min(a, b), hi = std::max(a, b);
    auto it = first_third.find(edge_key(a, b));
    if (it == first_third.end()) {
      const Vec3 pl = in.vertices.row(lo), ph = in.vertices.row(hi);
      const int i = point((2 * pl + ph) / 3);
      point((pl + 2 * ph) / 3);
      it = first_third.emplace(edge_key(a, b), i).first;
    }
    return it->second + ((a == lo) == (k == 1) ? 0 : 1);
  };
  Mesh out;
  out.triangles.resize(9 * T, 3);
  for (Eigen::Index t = 0; t < T; ++t) {
    const int a = in.triangles(t, 0), b = in.triangles(t, 1), c = in.triangles(t, 2);
    // P[i][j] = a + i/3 (b - a) + j/3 (c - a), i + j <= 3.
    int P[4][4];
    P[0][0] = a, P[3][0] = b, P[0][3] = c;
    P[1][0] = third(a, b, 1), P[2][0] = third(a, b, 2);
    P[0][1] = third(a, c, 1), P[0][2] = third(a, c, 2);
    P[2][1] = third(b, c, 1), P[1][2] = third(b, c, 2);
    P[1][1] = point((in.vertices.row(a) + in.vertices.row(b) + in.vertices.row(c)).transpose() / 3);
    Eigen::Index k = 9 * t;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; i + j < 3; ++j) {
        out.triangles.row(k++) << P[i][j], P[i + 1][j], P[i][j + 1];
        if (i + j < 2) out.triangles.row(k++) << P[i + 1][j], P[i + 1][j + 1], P[i][j + 1];
      }
  }
  out.vertices = with_added(in.vertices, added);
  return out;
}

// The scan subdivided `level` times (0 = as read), built on first use.
const Mesh* scan_level(int level) {
  static std::vector<std::unique_ptr<Mesh>> levels;
  const Mesh* base = load(kScan);
  if (!base) return nullptr;
  if (levels.empty()) levels.push_back(std::make_unique<Mesh>(*base));
  while (static_cast<int>(levels.size()) <= level) levels.push_back(std::make_unique<Mesh>(subdivide(*levels.back())));
  return levels[static_cast<size_t>(level)].get();
}

// The scan's analysis (topology, fields, skin, frame, visible skin), so each
// stage can be timed alone on the inputs the detector would give it.
const SurfaceAnalysis* scan_analysis() {
  static std::unique_ptr<SurfaceAnalysis> a;
  if (!a && load(kScan)) a = std::make_unique<SurfaceAnalysis>(analyse_surface(*load(kScan), {}));
  return a.get();
}

void set_size_counters(benchmark::State& state, const Mesh& m) {
  state.counters["vertices"] = static_cast<double>(m.vertices.rows());
  state.counters["triangles"] = static_cast<double>(m.triangles.rows());
}

// ---- stages on the scan ------------------------------------------------------

void BM_Scan_BuildTopology(benchmark::State& state) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  const double tol = default_weld_tolerance(*m);
  for (auto _ : state) benchmark::DoNotOptimize(build_topology(*m, tol));
  set_size_counters(state, *m);
}
BENCHMARK(BM_Scan_BuildTopology)->Unit(benchmark::kMillisecond);

void BM_Scan_ComputeSurfaceFields(benchmark::State& state) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  const SurfaceAnalysis& a = *scan_analysis();
  for (auto _ : state) benchmark::DoNotOptimize(compute_surface_fields(*m, a.topology));
  set_size_counters(state, *m);
}
BENCHMARK(BM_Scan_ComputeSurfaceFields)->Unit(benchmark::kMillisecond);

void BM_Scan_DetectFrame(benchmark::State& state) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  const SurfaceAnalysis& a = *scan_analysis();
  for (auto _ : state) benchmark::DoNotOptimize(detect_frame(*m, a.topology, a.skin, {}));
  set_size_counters(state, *m);
}
BENCHMARK(BM_Scan_DetectFrame)->Unit(benchmark::kMillisecond);

void BM_Scan_FrontVisibleSkin(benchmark::State& state) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  const SurfaceAnalysis& a = *scan_analysis();
  for (auto _ : state) benchmark::DoNotOptimize(front_visible_skin(*m, a.topology, a.skin, a.frame));
  set_size_counters(state, *m);
}
BENCHMARK(BM_Scan_FrontVisibleSkin)->Unit(benchmark::kMillisecond);

void BM_Scan_FindGeometricLandmarks(benchmark::State& state) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  const SurfaceAnalysis& a = *scan_analysis();
  const GeometricOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(find_geometric_landmarks(*m, a, options));
  set_size_counters(state, *m);
}
BENCHMARK(BM_Scan_FindGeometricLandmarks)->Unit(benchmark::kMillisecond);

// The scan's texture images, decoded once.
const std::vector<Texture>& scan_textures() {
  static const std::vector<Texture> t = load(kScan) ? load_material_textures(*load(kScan)) : std::vector<Texture>{};
  return t;
}

void BM_Scan_VertexColours(benchmark::State& state) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  const SurfaceAnalysis& a = *scan_analysis();
  for (auto _ : state) benchmark::DoNotOptimize(vertex_colours(*m, a.topology, scan_textures()));
  set_size_counters(state, *m);
}
BENCHMARK(BM_Scan_VertexColours)->Unit(benchmark::kMillisecond);

// Skin model, lips and brows from the colours, given the geometric
// landmarks; with lookup, the colour lookup too (the texture stage as the
// detector runs it).
void texture_search(benchmark::State& state, bool with_lookup) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  const SurfaceAnalysis& a = *scan_analysis();
  const DetectOptions o;
  const Landmarks geometric = find_geometric_landmarks(*m, a, o.geometric);
  const VertexColours looked_up = vertex_colours(*m, a.topology, scan_textures());
  const SearchContext ctx{*m, a, o.geometric};
  for (auto _ : state) {
    Landmarks l = geometric;
    find_texture_landmarks(ctx, with_lookup ? vertex_colours(*m, a.topology, scan_textures()) : looked_up,
                           o.texture_models, o.texture, l);
    benchmark::DoNotOptimize(l);
  }
  set_size_counters(state, *m);
}
void BM_Scan_FindTextureLandmarks(benchmark::State& state) { texture_search(state, false); }
BENCHMARK(BM_Scan_FindTextureLandmarks)->Unit(benchmark::kMillisecond);
void BM_Scan_TextureStage(benchmark::State& state) { texture_search(state, true); }
BENCHMARK(BM_Scan_TextureStage)->Unit(benchmark::kMillisecond);

// ---- the whole detector ------------------------------------------------------

void detect_on(benchmark::State& state, const std::string& relative) {
  const Mesh* m = load(relative);
  if (!require(state, m, relative)) return;
  for (auto _ : state) benchmark::DoNotOptimize(detect_landmarks(*m));
  set_size_counters(state, *m);
}

void BM_Scan_DetectLandmarks(benchmark::State& state) { detect_on(state, kScan); }
BENCHMARK(BM_Scan_DetectLandmarks)->Unit(benchmark::kMillisecond);

void BM_Scan_DetectLandmarksWithTexture(benchmark::State& state) {
  const Mesh* m = load(kScan);
  if (!require(state, m, kScan)) return;
  for (auto _ : state) benchmark::DoNotOptimize(detect_landmarks(*m, {}, scan_textures()));
  set_size_counters(state, *m);
}
BENCHMARK(BM_Scan_DetectLandmarksWithTexture)->Unit(benchmark::kMillisecond);

void BM_Ict_DetectLandmarks(benchmark::State& state) { detect_on(state, kIct); }
BENCHMARK(BM_Ict_DetectLandmarks)->Unit(benchmark::kMillisecond);

// ICT neutral with Gaussian noise of 0.1 % of its size (a fifth of its
// median edge, copies of a position alike): the detector searches a copy
// smoothed by 20 rounds (denoise.hpp), which this times.
void BM_IctNoisy_DetectLandmarks(benchmark::State& state) {
  static std::unique_ptr<Mesh> noisy;
  if (!noisy && load(kIct)) noisy = std::make_unique<Mesh>(testing::jittered(*load(kIct), 1e-3, 1));
  if (!require(state, noisy.get(), kIct)) return;
  for (auto _ : state) benchmark::DoNotOptimize(detect_landmarks(*noisy));
  set_size_counters(state, *noisy);
}
BENCHMARK(BM_IctNoisy_DetectLandmarks)->Unit(benchmark::kMillisecond);

// ---- scaling: the scan subdivided 0..4 times (8.8k .. ~2.2M vertices) ---------

// Detection on a large mesh, with where the time goes and the peak memory.
void detect_large(benchmark::State& state, const Mesh& m) {
  std::map<std::string, double> stage_ms;  // per-stage time, summed over iterations
  for (auto _ : state) {
    const Detection d = detect_landmarks(m);
    for (const auto& [stage, ms] : d.timings_ms) stage_ms[stage] += ms;
    state.counters["bending_correlation"] = d.bending_correlation;
    state.counters["smoothing_rounds"] = d.smoothing_rounds;
    benchmark::DoNotOptimize(d.landmarks);
  }
  state.SetComplexityN(static_cast<int64_t>(m.vertices.rows()));
  set_size_counters(state, m);
  // Where the time goes at this size (milliseconds per detection).
  for (const auto& [stage, ms] : stage_ms) {
    if (stage == "total") continue;
    std::string name = "ms_" + stage;
    for (char& c : name)
      if (c == ' ') c = '_';
    state.counters[name] = benchmark::Counter(ms / double(state.iterations()));
  }
  // Peak resident memory of the process so far, which (the series running
  // in increasing size) is the largest mesh's detection plus the smaller
  // levels kept for reuse (about a third of the largest level's arrays).
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_MiB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void BM_Scaling_DetectLandmarks(benchmark::State& state) {
  const Mesh* m = scan_level(static_cast<int>(state.range(0)));
  if (!require(state, m, kScan)) return;
  detect_large(state, *m);
}
BENCHMARK(BM_Scaling_DetectLandmarks)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

// The million-vertex head: the scan in thirds, then twice 1-to-4
// (1.27M vertices, 2.5M triangles). Run alone
// (--benchmark_filter=BM_Scan1M), its peak memory is this mesh's detection
// and the mesh itself.
void BM_Scan1M_DetectLandmarks(benchmark::State& state) {
  static std::unique_ptr<Mesh> mesh;
  if (!mesh && load(kScan)) mesh = std::make_unique<Mesh>(subdivide(subdivide(subdivide_in_thirds(*load(kScan)))));
  if (!require(state, mesh.get(), kScan)) return;
  detect_large(state, *mesh);
}
BENCHMARK(BM_Scan1M_DetectLandmarks)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
