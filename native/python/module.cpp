// facerig_native: the core for Python (Blender's). Thin by design: numpy
// arrays in, plain dicts and numpy arrays out, the same JSON shape as the CLI.
#include <algorithm>
#include <type_traits>
#include <variant>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "facerig/geometry.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/landmarks_json.hpp"
#include "facerig/face_rig.hpp"
#include "facerig/presets.hpp"
#include "facerig/rig_json.hpp"
#include "facerig/obj_reader.hpp"
#include "facerig/texture.hpp"

namespace py = pybind11;
using namespace facerig;

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

Mesh mesh_from_arrays(const DoubleArray& vertices, const IntArray& triangles, const std::optional<DoubleArray>& uvs) {
  if (vertices.ndim() != 2 || (vertices.shape(0) > 0 && vertices.shape(1) != 3))
    throw InputError("vertices must be an (N, 3) array");
  if (triangles.ndim() != 2 || (triangles.shape(0) > 0 && triangles.shape(1) != 3))
    throw InputError("triangles must be a (T, 3) array");
  Mesh m;
  m.vertices = Eigen::Map<const Points>(vertices.data(), vertices.shape(0), 3);
  m.triangles = Eigen::Map<const Triangles>(triangles.data(), triangles.shape(0), 3);
  if (uvs) {
    if (uvs->ndim() != 2 || uvs->shape(0) != 3 * triangles.shape(0) || uvs->shape(1) != 2)
      throw InputError("uvs must be a (3T, 2) array: one UV per triangle corner");
    m.corner_uvs = Eigen::Map<const CornerUVs>(uvs->data(), uvs->shape(0), 2);
  }
  return m;
}

// The texels of an (H, W, 3 or 4) array as the Image's bytes (alpha is
// ignored); float values 0-1 are rounded to the nearest 1/255, clamped (a
// NaN counts as 0).
template <class T>
void copy_texels(const py::array& array, Image& image, size_t channels) {
  const auto values = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(array);
  const T* src = values.data();
  const size_t pixels = image.rgb.size() / 3;
  for (size_t p = 0; p < pixels; ++p)
    for (size_t c = 0; c < 3; ++c) {
      const T v = src[channels * p + c];
      if constexpr (std::is_same_v<T, uint8_t>) image.rgb[3 * p + c] = v;
      else image.rgb[3 * p + c] = v > 0 ? static_cast<uint8_t>(std::min(v, T(1)) * 255 + T(0.5)) : 0;
    }
}

// An image from numpy: (H, W, 3 or 4), rows from the top, uint8 0-255 or
// float 0-1 (alpha is ignored).
Image image_from_array(const py::array& array) {
  if (array.ndim() != 3 || (array.shape(2) != 3 && array.shape(2) != 4))
    throw InputError("an image must be an (H, W, 3) or (H, W, 4) array");
  Image image;
  image.height = static_cast<int>(array.shape(0));
  image.width = static_cast<int>(array.shape(1));
  const size_t channels = array.shape(2), pixels = static_cast<size_t>(image.width) * image.height;
  if (pixels == 0) throw InputError("an image must have at least one pixel");
  image.rgb.resize(pixels * 3);
  if (array.dtype().is(py::dtype::of<uint8_t>())) copy_texels<uint8_t>(array, image, channels);
  else copy_texels<float>(array, image, channels);
  return image;
}

// One material's texture: None, an image, {udim: image} for UDIM tiles, or
// an image file's path (loaded by the core, UDIM tiles included).
Texture texture_from_python(const py::handle& item) {
  Texture t;
  if (item.is_none()) return t;
  if (py::isinstance<py::str>(item)) return load_texture(item.cast<std::string>());
  if (py::isinstance<py::dict>(item)) {
    for (const auto& [tile, image] : item.cast<py::dict>())
      t.tiles.push_back({tile.cast<int>(), image_from_array(py::array::ensure(image))});
    return t;
  }
  t.tiles.push_back({0, image_from_array(py::array::ensure(item))});
  return t;
}

py::array_t<float> image_to_array(const Image& image) {
  py::array_t<float> out({image.height, image.width, 3});
  std::transform(image.rgb.begin(), image.rgb.end(), out.mutable_data(), [](uint8_t c) { return c / 255.0f; });
  return out;
}

std::optional<Vec3> vector_or_none(const std::optional<std::array<double, 3>>& v) {
  if (!v) return std::nullopt;
  return Vec3((*v)[0], (*v)[1], (*v)[2]);
}

py::array_t<int> int_array(const std::vector<int>& v) { return py::array_t<int>(v.size(), v.data()); }

py::dict detect(const DoubleArray& vertices, const IntArray& triangles, const std::optional<DoubleArray>& uvs,
                const std::optional<IntArray>& triangle_materials, const std::optional<py::list>& images,
                const std::optional<DoubleArray>& vertex_colors, const std::optional<std::string>& texture_models,
                const std::optional<std::array<double, 3>>& up, const std::optional<std::array<double, 3>>& front,
                bool refine_pitch, bool traces, bool colours, const std::map<std::string, double>& settings) {
  Mesh mesh = mesh_from_arrays(vertices, triangles, uvs);
  // An empty array is "no materials", as read_obj returns for a file without them.
  if (triangle_materials && triangle_materials->size() > 0) {
    if (triangle_materials->ndim() != 1 || triangle_materials->shape(0) != triangles.shape(0))
      throw InputError("triangle_materials must have one entry per triangle");
    mesh.triangle_material.assign(triangle_materials->data(), triangle_materials->data() + triangles.shape(0));
  }
  if (vertex_colors) {
    if (vertex_colors->ndim() != 2 || vertex_colors->shape(0) != vertices.shape(0) || vertex_colors->shape(1) < 3)
      throw InputError("vertex_colors must be an (N, 3) array of RGB 0-1");
    mesh.vertex_colours.resize(vertex_colors->shape(0), 3);
    const auto c = vertex_colors->unchecked<2>();
    for (py::ssize_t i = 0; i < c.shape(0); ++i) mesh.vertex_colours.row(i) << c(i, 0), c(i, 1), c(i, 2);
  }
  std::vector<Texture> textures;
  if (images)
    for (const auto& item : *images) textures.push_back(texture_from_python(item));
  DetectOptions options;
  options.frame.up_hint = vector_or_none(up);
  options.frame.front_hint = vector_or_none(front);
  options.refine_pitch = refine_pitch;
  if (texture_models) options.texture_models = texture_models_from_json(*texture_models);
  for (const auto& [name, value] : settings) set_detect_option(options, name, value);
  Detection d;
  {
    py::gil_scoped_release unlocked;  // Blender's UI keeps drawing meanwhile
    d = detect_landmarks(mesh, options, textures);
  }
  py::dict out = py::module_::import("json").attr("loads")(detection_to_json(d, "", ""));
  if (traces) {
    py::list list;
    for (const auto& t : d.traces) {
      py::dict item;
      item["feature"] = t.feature;
      item["region"] = int_array(t.region);
      item["candidates"] = int_array(t.candidates);
      item["chosen"] = int_array(t.chosen);
      list.append(item);
    }
    out["traces"] = list;
  }
  if (colours) {
    out["vertex_rgb"] = d.colours.rgb;
    std::vector<int> valid(d.colours.valid.begin(), d.colours.valid.end());
    out["vertex_rgb_valid"] = int_array(valid);
  }
  return out;
}

py::dict surface_fields(const DoubleArray& vertices, const IntArray& triangles) {
  const Mesh mesh = mesh_from_arrays(vertices, triangles, std::nullopt);
  validate(mesh);
  const Topology topo = build_topology(mesh, default_weld_tolerance(mesh));
  const SurfaceFields f = compute_surface_fields(mesh, topo);
  py::dict out;
  out["normals"] = f.normals;
  out["area"] = f.area;
  out["angle_deficit"] = f.angle_deficit;
  out["gaussian"] = f.gaussian;
  out["mean"] = f.mean;
  out["normal_rate"] = f.normal_rate;
  out["gaussian_equalized"] = equalize_histogram(f.gaussian);
  out["part"] = int_array(topo.part);
  out["piece"] = int_array(unwelded_parts(mesh));
  std::vector<int> boundary(topo.boundary.begin(), topo.boundary.end());
  out["boundary"] = int_array(boundary);
  return out;
}

py::dict read_obj_file(const std::string& path, bool load_images) {
  const Mesh m = read_obj(path);
  py::dict out;
  out["vertices"] = m.vertices;
  out["triangles"] = m.triangles;
  if (m.corner_uvs.rows()) out["corner_uvs"] = m.corner_uvs;
  out["triangle_material"] = int_array(m.triangle_material);
  py::list textures;
  for (const auto& mat : m.materials) textures.append(mat.texture_path);
  out["material_textures"] = textures;
  if (m.vertex_colours.rows()) out["vertex_colors"] = m.vertex_colours;
  if (load_images) {
    std::vector<std::string> problems;
    py::list images;
    for (const Texture& t : load_material_textures(m, &problems)) {
      if (t.empty()) {
        images.append(py::none());
      } else if (t.tiles.size() == 1 && t.tiles[0].udim == 0) {
        images.append(image_to_array(t.tiles[0].image));
      } else {
        py::dict tiles;
        for (const auto& tile : t.tiles) tiles[py::int_(tile.udim)] = image_to_array(tile.image);
        images.append(tiles);
      }
    }
    out["images"] = images;
    out["image_problems"] = problems;
  }
  return out;
}

Vec3 vec3(const py::handle& h) {
  const auto v = h.cast<std::array<double, 3>>();
  return {v[0], v[1], v[2]};
}

// The landmarks and frame of a detect_landmarks result.
std::pair<Landmarks, HeadFrame> detection_from_dict(const py::dict& detection) {
  Landmarks l;
  const py::dict points = detection["landmarks"].cast<py::dict>();
  for (int i = 0; i < kLandmarkCount; ++i) {
    const char* name = landmark_name(static_cast<Landmark>(i));
    if (!points.contains(name) || points[name].is_none()) continue;
    l.points[i].found = true;
    l.points[i].position = vec3(points[name]["xyz"]);
  }
  const py::dict fr = detection["frame"].cast<py::dict>();
  HeadFrame f;
  f.left = vec3(fr["left"]);
  f.up = vec3(fr["up"]);
  f.front = vec3(fr["front"]);
  f.nose = vec3(fr["nose_tip"]);
  f.width = fr["width"].cast<double>();
  return {l, f};
}

py::array_t<double> double_array(const std::vector<double>& v) { return py::array_t<double>(v.size(), v.data()); }

Points points_of(const DoubleArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw InputError(std::string(what) + " must be an (N, 3) array");
  return Eigen::Map<const Points>(a.data(), a.shape(0), 3);
}

// The rig of a head from a detect_landmarks result (its landmarks and frame).
FaceRig build_rig(const DoubleArray& vertices, const IntArray& triangles, const py::dict& detection,
                  const std::optional<std::variant<std::string, std::vector<std::string>>>& presets) {
  const Mesh mesh = mesh_from_arrays(vertices, triangles, std::nullopt);
  validate(mesh);
  const auto [l, f] = detection_from_dict(detection);
  RigOptions options;  // (a detection without its noise entry: the rig measures the noise)
  if (detection.contains("noise")) {
    const py::dict noise = detection["noise"].cast<py::dict>();
    if (noise.contains("smoothing_rounds")) options.smoothing_rounds = noise["smoothing_rounds"].cast<int>();
  }
  if (presets) {
    const auto* one = std::get_if<std::string>(&*presets);
    for (const std::string& text : one ? std::vector<std::string>{*one} : std::get<std::vector<std::string>>(*presets))
      for (Preset& p : parse_presets(text)) options.expressions.push_back(std::move(p));
  }
  return build_face_rig(mesh, l, f, options);
}

FaceRig rig_from_json_text(const std::string& text, const DoubleArray& vertices, const IntArray& triangles) {
  const Mesh mesh = mesh_from_arrays(vertices, triangles, std::nullopt);
  validate(mesh);
  return rig_from_json(text, mesh);
}

py::list fields_of(const FaceRig& rig) {
  py::list fields;
  for (const MuscleField& m : rig.muscles.fields) {
    py::dict item;
    item["name"] = m.name;
    item["vertices"] = int_array(m.vertices);
    Points d(static_cast<Eigen::Index>(m.displacement.size()), 3);
    for (size_t i = 0; i < m.displacement.size(); ++i) d.row(static_cast<Eigen::Index>(i)) = m.displacement[i].transpose();
    item["displacement"] = d;
    fields.append(item);
  }
  return fields;
}

py::dict jaw_of(const FaceRig& rig) {
  const JawRig& jaw = rig.jaw;
  py::dict out;
  out["hinge_L"] = jaw.hinge_L;
  out["hinge_R"] = jaw.hinge_R;
  out["axis"] = jaw.axis;
  out["vertices"] = int_array(jaw.vertices);
  out["weights"] = double_array(jaw.weights);
  out["estimated"] = jaw.estimated;
  return out;
}

py::dict eyelid_of(const Eyelid& e) {
  py::dict out;
  out["centre"] = e.centre;
  out["axis"] = e.axis;
  out["radius"] = e.radius;
  out["centre_from"] = e.centre_from;
  out["vertices"] = int_array(e.vertices);
  out["turn"] = double_array(e.turn);
  out["stretch"] = double_array(e.stretch);
  out["slide"] = double_array(e.slide);
  out["widen_turn"] = double_array(e.widen_turn);
  out["path_vertices"] = int_array(e.path_vertices);
  py::array_t<double> path({static_cast<py::ssize_t>(e.path_vertices.size()), py::ssize_t{e.path_knots}, py::ssize_t{3}});
  for (size_t i = 0; i < e.path_offsets.size(); ++i)
    for (int c = 0; c < 3; ++c) path.mutable_data()[3 * i + c] = e.path_offsets[i][c];
  out["path_offsets"] = path;
  out["hold_vertices"] = int_array(e.hold_vertices);
  out["hold"] = double_array(e.hold);
  out["upper_rim"] = int_array(e.upper_rim);
  out["lower_rim"] = int_array(e.lower_rim);
  out["eyeball_parts"] = e.eyeball_parts;
  out["note"] = e.note;
  return out;
}

const Eyelid& eyelid_side(const FaceRig& rig, const std::string& side) {
  if (side == "L") return rig.eyelids.left;
  if (side == "R") return rig.eyelids.right;
  throw InputError("side must be 'L' or 'R', not '" + side + "'");
}

// A pose from contractions in muscle order and/or controls by name (as in the presets).
Pose pose_of(const FaceRig& rig, const std::optional<DoubleArray>& contractions,
             const std::map<std::string, double>& controls, double jaw, double blink_L, double blink_R) {
  Pose p;
  p.contractions.assign(rig.muscles.fields.size(), 0.0);
  if (contractions) {
    if (contractions->ndim() != 1 || static_cast<size_t>(contractions->shape(0)) != p.contractions.size())
      throw InputError("contractions must be a (" + std::to_string(p.contractions.size()) + ",) array, one per muscle");
    for (size_t k = 0; k < p.contractions.size(); ++k) p.contractions[k] = contractions->data()[k];
  }
  for (const auto& [name, value] : controls) add_control(p, rig, name, value);
  p.jaw += jaw;
  p.blink_L += blink_L;
  p.blink_R += blink_R;
  return p;
}

py::list presets_of(const std::string& text) {
  py::list out;
  for (const Preset& p : parse_presets(text)) {
    py::dict item, controls;
    item["name"] = p.name;
    item["about"] = p.about;
    for (const auto& [k, v] : p.controls) controls[py::str(k)] = v;
    item["controls"] = controls;
    out.append(item);
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(facerig_native, m) {
  m.doc() = "Face auto-rig core: landmark detection on head meshes.";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.def("detect_landmarks", &detect, py::arg("vertices"), py::arg("triangles"), py::arg("uvs") = py::none(),
        py::arg("triangle_materials") = py::none(), py::arg("images") = py::none(),
        py::arg("vertex_colors") = py::none(), py::arg("texture_models") = py::none(), py::arg("up") = py::none(),
        py::arg("front") = py::none(), py::arg("refine_pitch") = true, py::arg("traces") = false,
        py::arg("colours") = false, py::arg("options") = std::map<std::string, double>{},
        "Find the facial landmarks. vertices (N,3) float, triangles (T,3) int, uvs (3T,2) per corner or None;\n"
        "triangle_materials (T,) int and images (one per material: None, an (H,W,3|4) uint8 or 0-1 float array with\n"
        "rows from the top, {udim: array}, or an image file's path) give the colour, or vertex_colors (N,3) 0-1; texture_models: the JSON\n"
        "text of train-texture (default: built in). up/front: optional axis hints; options: detection constants by\n"
        "name (see detect_options()). Returns the landmark JSON as a dict (see landmarks.md); with traces=True also\n"
        "what every feature search looked at, with colours=True the colour each vertex got. Raises InputError on bad input.");
  m.def("surface_fields", &surface_fields, py::arg("vertices"), py::arg("triangles"),
        "Per-vertex normals, mixed Voronoi area, Gaussian and mean curvature (Meyer 2002), normal change rate,\n"
        "histogram-equalised Gaussian curvature, connected part (coincident vertices welded), piece (connected\n"
        "as the triangles index it, nothing welded) and boundary flags.");
  m.def("read_obj", &read_obj_file, py::arg("path"), py::arg("load_images") = false,
        "Read an OBJ file (OpenMesh) into arrays; load_images=True also decodes the materials' images.");
  py::class_<FaceRig>(m, "FaceRig",
                      "A head's muscle rig: muscles (Waters linear and sphincter), jaw, eyelids, and the separate\n"
                      "parts that follow the skin. Build with build_rig or rig_from_json; pose with evaluate.")
      .def_property_readonly("vertex_count", [](const FaceRig& r) { return r.vertex_count; })
      .def_property_readonly("muscle_names", &FaceRig::muscle_names, "The muscles in contraction order.")
      .def_property_readonly("notes", [](const FaceRig& r) { return r.notes; },
                             "Landmarks the rig estimated, eyes with nothing to close, ...")
      .def_property_readonly("landmarks", [](const FaceRig& r) {
        py::dict out;
        for (int i = 0; i < kLandmarkCount; ++i) {
          const LandmarkPoint& p = r.landmarks.points[static_cast<size_t>(i)];
          const char* name = landmark_name(static_cast<Landmark>(i));
          if (!p.found) {
            out[name] = py::none();
            continue;
          }
          py::dict item;
          item["xyz"] = p.position;
          item["how"] = p.reason.empty() ? "detected" : p.reason;
          out[name] = item;
        }
        return out;
      }, "The landmarks the rig was placed from: {name: {'xyz', 'how': 'detected' | 'estimated' | 'mirrored ...'} | None}.")
      .def("fields", &fields_of,
           "Each muscle's field: [{'name', 'vertices' (K,) int, 'displacement' (K,3) at full contraction}].")
      .def_property_readonly("jaw", &jaw_of,
                             "{'hinge_L', 'hinge_R', 'axis' (unit, R to L), 'vertices', 'weights' (0, 1], 'estimated'}:\n"
                             "opening by a turns vertex i by weights[i] * a about the hinge axis.")
      .def("eyelid", [](const FaceRig& r, const std::string& side) { return eyelid_of(eyelid_side(r, side)); },
           py::arg("side"),
           "One eye ('L' or 'R'): {'centre', 'axis', 'radius', 'centre_from', 'vertices', 'turn' (radians at a\n"
           "full blink), 'stretch' (relative change of the distance from the axis), 'slide' (along the axis),\n"
           "'widen_turn' (radians per unit of a blink below 0), 'path_vertices', 'path_offsets' (V, 3, 3: each\n"
           "one's offsets at a blink of 1/4, 1/2, 3/4), 'hold_vertices', 'hold' (the share of the muscles' pull a full blink holds back there),\n"
           "'upper_rim', 'lower_rim', 'eyeball_parts', 'note'}.")
      .def_property_readonly("followers", [](const FaceRig& r) {
        py::dict d;
        d["vertices"] = int_array(r.followers.vertices);
        d["anchors"] = int_array(r.followers.anchors);
        return d;
      }, "Separate parts on the skin: vertices[i] moves as anchors[i] does.")
      .def("evaluate", [](const FaceRig& r, const DoubleArray& rest, const std::optional<DoubleArray>& contractions,
                          const std::map<std::string, double>& controls, double jaw, double blink_L, double blink_R) {
        const Points x = evaluate(r, points_of(rest, "rest"), pose_of(r, contractions, controls, jaw, blink_L, blink_R));
        return x;
      }, py::arg("rest"), py::arg("contractions") = py::none(), py::arg("controls") = std::map<std::string, double>{},
         py::arg("jaw") = 0.0, py::arg("blink_L") = 0.0, py::arg("blink_R") = 0.0,
         "The posed vertices (N,3). contractions: (M,) in muscle_names order; controls: {name: value} as in the\n"
         "presets (a muscle, a muscle without _L/_R for both, 'jaw' in degrees, 'blink', 'blink_L', 'blink_R');\n"
         "jaw: radians (positive opens); blink_L/blink_R: 0 open .. 1 closed. All add up.")
      .def("pose", [](const FaceRig& r, const std::map<std::string, double>& controls) {
        const Pose p = pose_of(r, std::nullopt, controls, 0.0, 0.0, 0.0);
        py::dict out;
        out["contractions"] = double_array(p.contractions);
        out["jaw"] = p.jaw;
        out["blink_L"] = p.blink_L;
        out["blink_R"] = p.blink_R;
        return out;
      }, py::arg("controls"),
         "What controls {name: value} (the presets' grammar) come to: {'contractions' (M,) in muscle_names order,\n"
         "'jaw' radians, 'blink_L', 'blink_R'}. Raises InputError for a name that is not a control.")
      .def("eyelid_gap", [](const FaceRig& r, const DoubleArray& positions, const std::string& side) {
        return eyelid_gap(points_of(positions, "positions"), eyelid_side(r, side));
      }, py::arg("positions"), py::arg("side"), "Largest distance between the eye's rims at these positions.")
      .def("to_json", &rig_to_json, "The rig file text (as facerig rig writes).");
  m.def("build_rig", &build_rig, py::arg("vertices"), py::arg("triangles"), py::arg("detection"),
        py::arg("presets") = py::none(),
        "The FaceRig of a head from a detect_landmarks result (its landmarks, frame and noise). `presets`: a\n"
        "presets table's JSON text (native/data/presets.json's format), or a list of them, whose expressions the\n"
        "muscles are made to pose without folds (None: each muscle on its own and the built-in pairs only).");
  m.def("rig_from_json", &rig_from_json_text, py::arg("text"), py::arg("vertices"), py::arg("triangles"),
        "A FaceRig read back from its JSON text (muscle fields worked out again from their parameters).");
  m.def("parse_presets", &presets_of, py::arg("text"),
        "The presets table (native/data/presets.json's format): [{'name', 'about', 'controls': {name: value}}].");
  m.def("landmark_names", [] {
    std::vector<std::string> names;
    for (int i = 0; i < kLandmarkCount; ++i) names.emplace_back(landmark_name(static_cast<Landmark>(i)));
    return names;
  });
  m.def("detect_options", [] {
    std::map<std::string, double> out;
    const DetectOptions defaults;
    for (const auto& [name, member] : geometric_option_fields()) out[name] = defaults.geometric.*member;
    for (const auto& [name, member] : texture_option_fields()) out[name] = defaults.texture.*member;
    return out;
  }, "The detector's tunable constants (geometric and texture search) and their defaults (lengths in head widths).");
  m.def("default_texture_models", [] { return texture_models_to_json(default_texture_models()); },
        "The built-in lip and brow colour models, as the JSON text train-texture writes.");
  m.attr("__version__") = "0.1.0";
}
