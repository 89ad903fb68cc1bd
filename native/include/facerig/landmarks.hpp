#pragma once
// The 21 feature points of the method (../shared/data/landmarks.md) and the
// detector that finds them: detect_landmarks(mesh, options).
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "facerig/colour_model.hpp"
#include "facerig/denoise.hpp"
#include "facerig/frame.hpp"
#include "facerig/geometry.hpp"
#include "facerig/mesh.hpp"
#include "facerig/texture.hpp"
#include "facerig/texture_options.hpp"
#include "facerig/topology.hpp"
#include "facerig/vertex_colours.hpp"

namespace facerig {

enum class Landmark {
  mouth_corner_L, mouth_corner_R, eye_outer_L, eye_outer_R, eye_inner_L, eye_inner_R, nose_tip,
  nose_wing_L, nose_wing_R, ear_root_L, ear_root_R, jaw_hinge_L, jaw_hinge_R,
  brow_inner_L, brow_inner_R, brow_outer_L, brow_outer_R, lip_upper_center, lip_lower_center,
  lip_corner_L, lip_corner_R,
};
constexpr int kLandmarkCount = 21;
constexpr int kGeometricCount = 13;  // the first 13 come from shape, the rest from colour
// An eye is wider than this share of the head's width (about 0.2: "five
// eyes"); corners found closer together are no eye's.
constexpr double kLeastEyeWidth = 0.05;

const char* landmark_name(Landmark l);
std::optional<Landmark> landmark_from_name(const std::string& name);

struct LandmarkPoint {
  bool found = false;
  int vertex = -1;        // index into the input's vertices
  Vec3 position = Vec3::Zero();
  double confidence = 0;  // 0..1, how clearly the feature stood out
  std::string reason;     // why it is missing, when !found
};

// A landmark the rig estimated at `position` (no vertex, no confidence,
// reason "estimated").
inline LandmarkPoint estimated_at(const Vec3& position) { return {true, -1, position, 0, "estimated"}; }

struct Landmarks {
  std::array<LandmarkPoint, kLandmarkCount> points;
  LandmarkPoint& operator[](Landmark l) { return points[static_cast<int>(l)]; }
  const LandmarkPoint& operator[](Landmark l) const { return points[static_cast<int>(l)]; }
};

// Every tunable of the geometric search. Lengths are fractions of the head's
// width (HeadFrame::width), so the same numbers hold at any scale. Seeds are
// (left, up) offsets from the nose tip, placed by the "three courts, five
// eyes" proportions: eyes one fifth of the width out from the midline and a
// little under a third of the face height above the nose tip, the mouth a
// quarter of the width below it, the ears at the sides.
// (Noise, NoiseOptions: a noisy surface is searched on a smoothed copy, and
// the landmarks are put back on the input's own vertices.)
struct GeometricOptions : NoiseOptions {
  double eye_seed_x = 0.19, eye_seed_y = 0.20, eye_radius = 0.12;
  double eye_corner_band = 0.02;  // the corners lie within this of the eye slit's mid-line
  double mouth_seed_y = -0.23, mouth_radius = 0.16;
  double nose_wing_seed_x = 0.11, nose_wing_seed_y = -0.03, nose_wing_radius = 0.07;
  double nose_wing_low = -0.05, nose_wing_high = 0.02;  // heights (from the tip) where the wing is widest
  double nose_wing_facing = 0.9;  // the wing's side: facing outwards at least this share of the most outward
  double ear_radius = 0.33;      // region around the ear seed; its outer ring is skull
  double ear_height = 0.03;      // what stands this far out of the skull is ear,
  double ear_height_share = 0.0; // and at least this share of the ear's greatest height
  double ear_top_share = 0.3;    // the ear's top: the highest part standing out this share of its greatest height
  double ear_min_length = 0.12;  // an ear is at least this tall
  double hinge_forward = 0.03;   // jaw hinge: this far in front of the ear's front edge,
  double hinge_drop = 0.01;      // and this far below the ear's lowest point,
  double hinge_depth = 0.05;     // and up to this far inside the outermost surface there
  // The candidates are the fastest-folding vertices covering the share
  // 1 - candidate_quantile of the region's seen area (paper: normal
  // difference above a threshold; a share adapts it to every mesh's
  // resolution, density and noise).
  double candidate_quantile = 0.8;
  // The paper's second test: keep a candidate only where the sign of the
  // Gaussian curvature changes within its one-ring (1 = on, 0 = off), with
  // angle deficits under flat_angle radians counted as flat.
  double gaussian_sign_test = 0, flat_angle = 0.002;
  double eye_quantile = 0.9;  // the same for the eye opening: only its sharpest fold
  double merge_distance = 0.025;     // clustering threshold (paper section 2.2)
  // A slit (eye opening, mouth line) may break into several clusters along
  // its length; clusters within `slit_band` of the slit's line and `slit_gap`
  // of its ends are joined to it.
  // On a coarse mesh the gap is at least slit_gap_edges of its edges.
  double slit_band = 0.03, slit_gap = 0.05, slit_gap_edges = 4.0;
  double face_lean_degrees = 12.0;   // the eye line sits this far behind the mouth (pitch normalisation)
  double max_pitch_degrees = 30.0;   // larger pitch corrections are refused
};

// Every GeometricOptions field by name, so callers (CLI, Python, the JSON
// report) can list, read and set them without a copy of the list.
const std::vector<std::pair<const char*, double GeometricOptions::*>>& geometric_option_fields();
// Sets a field by name; throws InputError for an unknown name.
void set_geometric_option(GeometricOptions& options, const std::string& name, double value);

struct DetectOptions {
  FrameOptions frame;
  GeometricOptions geometric;
  TextureOptions texture;
  TextureModels texture_models = default_texture_models();  // or trained ones (facerig train-texture)
  bool refine_pitch = true;  // second pass in a frame levelled by the first pass's eyes and mouth
};
// Sets a GeometricOptions or TextureOptions field by name; throws InputError
// for an unknown name.
void set_detect_option(DetectOptions& options, const std::string& name, double value);

// What the search looked at: the surface, its frame and the visible skin.
struct SurfaceAnalysis {
  Topology topology;
  SurfaceFields fields;
  std::vector<char> skin;     // vertex on the head's skin (largest part)
  HeadFrame frame;
  std::vector<char> front;    // skin vertex seen from the front
};

using Timings = std::vector<std::pair<std::string, double>>;  // (stage, milliseconds)

// What one feature search looked at, for pictures and for debugging.
struct SearchTrace {
  std::string feature;          // e.g. "eye_L"
  std::vector<int> region;      // vertices reached by the growth
  std::vector<int> candidates;  // those that passed the candidate test
  std::vector<int> chosen;      // the cluster the landmarks came from
};

struct Detection {
  Landmarks landmarks;
  double bending_correlation = 1;  // of the input (denoise.hpp)
  int smoothing_rounds = 0;        // the search ran on a copy smoothed this much
  VertexColours colours;  // what the texture stage saw
  std::vector<SearchTrace> traces;
  SurfaceAnalysis analysis;  // of the surface searched (the smoothed copy when smoothing_rounds > 0)
  Timings timings_ms;  // per stage, then "total"
};

// Stages, each a pure function (benchmarked and tested alone). timings, when
// given, receives the milliseconds of each step.
SurfaceAnalysis analyse_surface(const Mesh& mesh, const FrameOptions& options, Timings* timings = nullptr);
std::vector<char> front_visible_skin(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                                     const HeadFrame& frame);
// traces, when given, receives what each feature search looked at.
Landmarks find_geometric_landmarks(const Mesh& mesh, const SurfaceAnalysis& analysis, const GeometricOptions& options,
                                   std::vector<SearchTrace>* traces = nullptr);

// The whole detector: validates the mesh (InputError on bad input), finds the
// frame, the 13 geometric landmarks and, from the colour of the skin
// (textures[m] is the image of mesh.materials[m]; see load_material_textures,
// or the mesh's vertex colours), the 8 texture landmarks; those are missing
// with the reason when the mesh has no colour.
Detection detect_landmarks(const Mesh& mesh, const DetectOptions& options = {},
                           const std::vector<Texture>& textures = {});

}  // namespace facerig
