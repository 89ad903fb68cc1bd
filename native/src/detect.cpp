// The detector's pipeline: surface -> frame -> visible skin -> features, with
// a second pass in a frame levelled by the first pass's eyes and mouth.
#include <chrono>
#include <cmath>

#include "facerig/denoise.hpp"
#include "facerig/features.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/texture_landmarks.hpp"
#include "facerig/visibility.hpp"

namespace facerig {
namespace {

// Front depth buffer: cells across the head's width (250 resolves the lids;
// 160 already costs accuracy), and how far behind the seen surface (in head
// widths) a vertex still counts as seen, so vertices on steep flanks (the
// nose's sides) do.
constexpr double kBufferCells = 250.0, kSeenTolerance = 0.008;

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

Vec3 midpoint(const Landmarks& l, Landmark a, Landmark b) { return 0.5 * (l[a].position + l[b].position); }

// How far (radians) the eyes lean back behind the mouth in this frame; NaN
// when the first pass did not find them.
double face_lean(const Landmarks& l, const HeadFrame& f) {
  for (Landmark k : {Landmark::eye_inner_L, Landmark::eye_inner_R, Landmark::eye_outer_L, Landmark::eye_outer_R,
                     Landmark::mouth_corner_L, Landmark::mouth_corner_R})
    if (!l[k].found) return std::nan("");
  const Vec3 eyes = 0.5 * (midpoint(l, Landmark::eye_inner_L, Landmark::eye_inner_R) +
                           midpoint(l, Landmark::eye_outer_L, Landmark::eye_outer_R));
  const Vec3 v = eyes - midpoint(l, Landmark::mouth_corner_L, Landmark::mouth_corner_R);
  return std::atan2(-v.dot(f.front), v.dot(f.up));
}

// A head whose eyes and mouth were all missed, or found as single points or
// out of all proportion, is not a face (a cube's corner can pass for a
// nose). Missing one of them is a detection failure the user can mend by
// hand, so it is not refused.
void refuse_non_face(const Landmarks& l, const HeadFrame& f) {
  auto distance = [&](Landmark a, Landmark b) { return (l[a].position - l[b].position).norm(); };
  auto spans = [&](Landmark a, Landmark b) { return l[a].found && l[b].found && distance(a, b) > 0.05 * f.width; };
  // "Five eyes": the gap between the eyes is about one eye wide, a third of
  // the outer corners' distance; half as wide again is still a face.
  const bool eyes = spans(Landmark::eye_inner_L, Landmark::eye_outer_L) &&
                    spans(Landmark::eye_inner_R, Landmark::eye_outer_R) &&
                    distance(Landmark::eye_inner_L, Landmark::eye_inner_R) <
                        0.65 * distance(Landmark::eye_outer_L, Landmark::eye_outer_R);
  const bool mouth = spans(Landmark::mouth_corner_L, Landmark::mouth_corner_R);
  if (!eyes && !mouth)
    throw InputError("the mesh does not look like a face: neither eye openings nor a mouth were found");
}

}  // namespace

std::vector<char> front_visible_skin(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                                     const HeadFrame& frame) {
  // The skin and the closed parts (eyeballs, teeth) occlude: they hide the
  // sockets behind them. Open parts (lashes, the thin shells some heads lay
  // over the eyes) would hide the lids.
  const double pixel = frame.width / kBufferCells;
  // Only the face is searched from the front, so only what lies in front of
  // it can matter: the back of the head, the ears and the neck are skipped
  // (and never count as seen).
  std::vector<char> occluders = skin;
  const std::vector<char> closed = closed_parts(topo);
  for (size_t v = 0; v < occluders.size(); ++v) {
    const Vec3 l = frame.local(mesh.vertices.row(static_cast<Eigen::Index>(v)).transpose()) / frame.width;
    const bool face = l.z() > -0.5 && std::abs(l.x()) < 0.4 && l.y() > -0.45 && l.y() < 0.45;
    occluders[v] = (occluders[v] || closed[topo.part[v]]) && face;
  }
  std::vector<char> seen = visible_along(mesh, frame.front, frame.up, pixel, kSeenTolerance * frame.width, &occluders);
  for (size_t v = 0; v < seen.size(); ++v) seen[v] = seen[v] && skin[v];
  return seen;
}

namespace {

// The frame and the visible skin, for a surface whose topology and fields are there.
void find_skin_and_frame(SurfaceAnalysis& a, const Mesh& mesh, const FrameOptions& options, Timings* timings) {
  Stopwatch clock;
  Skin skin = detect_skin_and_frame(mesh, a.topology, options);
  a.skin = std::move(skin.mask);
  a.frame = skin.frame;
  if (timings) timings->emplace_back("frame", clock.lap());
  a.front = front_visible_skin(mesh, a.topology, a.skin, a.frame);
  if (timings) timings->emplace_back("visibility", clock.lap());
}

// Landmarks found on a smoothed copy (denoise.hpp), put on the input: each
// at the input's vertex nearest to where it was found, among its vertex's
// part (smoothing slides vertices along the surface, so the copy's vertex
// itself may lie an edge away on the input). One that sat on its vertex
// takes that vertex's input position; one between vertices (the texture's)
// keeps its place, within the noise of the input's surface.
void put_on_input(Landmarks& landmarks, const Mesh& input, const Mesh& smoothed, const Topology& topo) {
  for (LandmarkPoint& p : landmarks.points) {
    if (!p.found || p.vertex < 0) continue;
    const bool on_vertex = p.position == smoothed.vertices.row(p.vertex).transpose();
    int nearest = p.vertex;
    double best = (input.vertices.row(p.vertex).transpose() - p.position).squaredNorm();
    for (int v = 0; v < topo.vertex_count(); ++v) {
      if (topo.representative[v] != v || topo.part[v] != topo.part[p.vertex]) continue;
      const double d = (input.vertices.row(v).transpose() - p.position).squaredNorm();
      if (d < best) best = d, nearest = v;
    }
    p.vertex = nearest;
    if (on_vertex) p.position = input.vertices.row(nearest).transpose();
  }
}

}  // namespace

SurfaceAnalysis analyse_surface(const Mesh& mesh, const FrameOptions& options, Timings* timings) {
  Stopwatch clock;
  SurfaceAnalysis a;
  a.topology = build_topology(mesh, default_weld_tolerance(mesh));
  if (timings) timings->emplace_back("topology", clock.lap());
  a.fields = compute_surface_fields(mesh, a.topology);
  if (timings) timings->emplace_back("curvature", clock.lap());
  find_skin_and_frame(a, mesh, options, timings);
  return a;
}

namespace {

// The landmarks on the front of the face: all that levelling the frame needs.
Landmarks find_front_landmarks(const SearchContext& ctx) {
  Landmarks out;
  find_nose(ctx, out);
  find_eye_corners(ctx, out);
  find_mouth_corners(ctx, out);
  return out;
}

}  // namespace

Landmarks find_geometric_landmarks(const Mesh& mesh, const SurfaceAnalysis& analysis, const GeometricOptions& options,
                                   std::vector<SearchTrace>* traces) {
  const SearchContext ctx{mesh, analysis, options, traces};
  Landmarks out = find_front_landmarks(ctx);
  find_ears(ctx, out);
  return out;
}

Detection detect_landmarks(const Mesh& input, const DetectOptions& options, const std::vector<Texture>& textures) {
  Detection d;
  Stopwatch total, clock;
  validate(input);
  d.analysis.topology = build_topology(input, default_weld_tolerance(input));
  d.timings_ms.emplace_back("topology", clock.lap());
  d.analysis.fields = compute_surface_fields(input, d.analysis.topology);
  d.timings_ms.emplace_back("curvature", clock.lap());
  // A noisy surface is searched smoothed (denoise.hpp), and the landmarks
  // are put back on the input's vertices at the end.
  d.bending_correlation = bending_correlation(input, d.analysis.topology, d.analysis.fields.normals);
  d.smoothing_rounds = smoothing_rounds(d.bending_correlation, options.geometric);
  Mesh smoothed;
  if (d.smoothing_rounds > 0) {
    smoothed = input;
    smoothed.vertices = taubin_smoothed(input, d.analysis.topology, d.smoothing_rounds);
    d.analysis.fields = compute_surface_fields(smoothed, d.analysis.topology);
  }
  const Mesh& mesh = d.smoothing_rounds > 0 ? smoothed : input;
  d.timings_ms.emplace_back("denoise", clock.lap());
  find_skin_and_frame(d.analysis, mesh, options.frame, &d.timings_ms);
  clock.lap();
  // (it refers to d.analysis, so it sees the levelled frame)
  const SearchContext ctx{mesh, d.analysis, options.geometric, &d.traces};
  // The first pass looks for the front of the face only; the ears (a tenth
  // of the search) are found in the frame that is kept.
  d.landmarks = find_front_landmarks(ctx);
  d.timings_ms.emplace_back("search", clock.lap());
  // A hinted axis is the caller's: levelling would turn it.
  const bool hinted = options.frame.up_hint || options.frame.front_hint;
  const double lean = face_lean(d.landmarks, d.analysis.frame);
  const double pitch = lean - options.geometric.face_lean_degrees * M_PI / 180.0;
  // A larger correction than the frame can be off by means the first pass
  // found something else than eyes and mouth: keep the first frame then.
  if (options.refine_pitch && !hinted && std::abs(pitch) < options.geometric.max_pitch_degrees * M_PI / 180.0) {
    d.analysis.frame = pitch_frame(d.analysis.frame, pitch, mesh, d.analysis.skin);
    d.analysis.front = front_visible_skin(mesh, d.analysis.topology, d.analysis.skin, d.analysis.frame);
    d.traces.clear();
    d.landmarks = find_geometric_landmarks(mesh, d.analysis, options.geometric, &d.traces);
    d.timings_ms.emplace_back("levelled search", clock.lap());
  } else {
    find_ears(ctx, d.landmarks);
    d.timings_ms.emplace_back("ears", clock.lap());
  }
  refuse_non_face(d.landmarks, d.analysis.frame);
  clock.lap();
  d.colours = vertex_colours(mesh, d.analysis.topology, textures);
  d.timings_ms.emplace_back("colour", clock.lap());
  find_texture_landmarks(ctx, d.colours, options.texture_models, options.texture, d.landmarks);
  d.timings_ms.emplace_back("texture", clock.lap());
  if (d.smoothing_rounds > 0) put_on_input(d.landmarks, input, smoothed, d.analysis.topology);
  d.timings_ms.emplace_back("total", total.lap());
  return d;
}

}  // namespace facerig
