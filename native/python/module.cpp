// facerig_native: the core for Python (Blender's). Thin by design: numpy
// arrays in, plain dicts and numpy arrays out, the same JSON shape as the CLI.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "facerig/geometry.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/landmarks_json.hpp"
#include "facerig/obj_reader.hpp"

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

std::optional<Vec3> vector_or_none(const std::optional<std::array<double, 3>>& v) {
  if (!v) return std::nullopt;
  return Vec3((*v)[0], (*v)[1], (*v)[2]);
}

py::array_t<int> int_array(const std::vector<int>& v) { return py::array_t<int>(v.size(), v.data()); }

py::dict detect(const DoubleArray& vertices, const IntArray& triangles, const std::optional<DoubleArray>& uvs,
                const std::optional<std::array<double, 3>>& up, const std::optional<std::array<double, 3>>& front,
                bool refine_pitch, bool traces, const std::map<std::string, double>& settings) {
  const Mesh mesh = mesh_from_arrays(vertices, triangles, uvs);
  DetectOptions options;
  options.frame.up_hint = vector_or_none(up);
  options.frame.front_hint = vector_or_none(front);
  options.refine_pitch = refine_pitch;
  for (const auto& [name, value] : settings) set_geometric_option(options.geometric, name, value);
  Detection d;
  {
    py::gil_scoped_release unlocked;  // Blender's UI keeps drawing meanwhile
    d = detect_landmarks(mesh, options);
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
  std::vector<int> boundary(topo.boundary.begin(), topo.boundary.end());
  out["boundary"] = int_array(boundary);
  return out;
}

py::dict read_obj_file(const std::string& path) {
  const Mesh m = read_obj(path);
  py::dict out;
  out["vertices"] = m.vertices;
  out["triangles"] = m.triangles;
  if (m.corner_uvs.rows()) out["corner_uvs"] = m.corner_uvs;
  out["triangle_material"] = int_array(m.triangle_material);
  py::list textures;
  for (const auto& mat : m.materials) textures.append(mat.texture_path);
  out["material_textures"] = textures;
  return out;
}

}  // namespace

PYBIND11_MODULE(facerig_native, m) {
  m.doc() = "Face auto-rig core: landmark detection on head meshes.";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.def("detect_landmarks", &detect, py::arg("vertices"), py::arg("triangles"), py::arg("uvs") = py::none(),
        py::arg("up") = py::none(), py::arg("front") = py::none(), py::arg("refine_pitch") = true,
        py::arg("traces") = false, py::arg("options") = std::map<std::string, double>{},
        "Find the facial landmarks. vertices (N,3) float, triangles (T,3) int, uvs (3T,2) per corner or None;\n"
        "up/front: optional axis hints; options: GeometricOptions fields by name (see geometric_options()). Returns the landmark JSON as a dict (see landmarks.md); with\n"
        "traces=True also what every feature search looked at. Raises InputError on bad input.");
  m.def("surface_fields", &surface_fields, py::arg("vertices"), py::arg("triangles"),
        "Per-vertex normals, mixed Voronoi area, Gaussian and mean curvature (Meyer 2002), normal change rate,\n"
        "histogram-equalised Gaussian curvature, connected part and boundary flags.");
  m.def("read_obj", &read_obj_file, py::arg("path"), "Read an OBJ file (OpenMesh) into arrays.");
  m.def("landmark_names", [] {
    std::vector<std::string> names;
    for (int i = 0; i < kLandmarkCount; ++i) names.emplace_back(landmark_name(static_cast<Landmark>(i)));
    return names;
  });
  m.def("geometric_options", [] {
    std::map<std::string, double> out;
    const GeometricOptions defaults;
    for (const auto& [name, member] : geometric_option_fields()) out[name] = defaults.*member;
    return out;
  }, "The detector's tunable constants and their defaults (lengths in head widths).");
  m.attr("__version__") = "0.1.0";
}
