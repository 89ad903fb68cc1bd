#include "facerig/obj_reader.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

namespace facerig {
namespace {

using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

// Quantised position as a hash key: exact duplicates only (what OpenMesh made).
struct PositionKey {
  float x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    const std::hash<float> h;
    return h(k.x) ^ (h(k.y) * 31) ^ (h(k.z) * 1009);
  }
};

// OpenMesh appends a copy of each corner of a face it could not attach; send
// those copies back to the original vertex so indices stay the file's.
std::vector<int> original_vertex_of(const PolyMesh& pm) {
  std::vector<int> original(pm.n_vertices());
  std::unordered_map<PositionKey, int, PositionHash> first_at;
  for (const auto vh : pm.vertices()) {
    const auto& p = pm.point(vh);
    const PositionKey key{p[0], p[1], p[2]};
    const bool copy = pm.status(vh).fixed_nonmanifold();
    auto found = first_at.find(key);
    if (copy && found != first_at.end()) {
      original[vh.idx()] = found->second;
    } else {
      original[vh.idx()] = vh.idx();
      if (!copy) first_at.emplace(key, vh.idx());
    }
  }
  return original;
}

std::vector<Material> materials_of(const PolyMesh& pm, const std::filesystem::path& folder,
                                   std::map<int, int>& material_of_texture_id) {
  std::vector<Material> materials;
  OpenMesh::MPropHandleT<std::map<int, std::string>> names;
  if (!pm.get_property_handle(names, "TextureMapping")) return materials;
  for (const auto& [id, file] : pm.property(names)) {
    material_of_texture_id[id] = static_cast<int>(materials.size());
    const std::filesystem::path p(file);
    materials.push_back({file, (p.is_absolute() ? p : folder / p).string()});
  }
  return materials;
}

// OpenMesh's line handling (trimString and its comment test), so our pass
// sees the statements OpenMesh sees.
bool obj_statement(std::string& line) {
  const size_t first = line.find_first_not_of(" \t\r\n"), last = line.find_last_not_of(" \t\r\n");
  if (first == std::string::npos) return false;
  line = line.substr(first, last - first + 1);
  return line[0] != '#' && !std::isspace(static_cast<unsigned char>(line[0]));
}

// What we read from the OBJ text ourselves, in one pass before OpenMesh
// (both found by fuzz_obj_reader):
// - The vertex colours ("v x y z r g b"). OpenMesh's colour code wrote past
//   its colour array ("vc" lines give colours without vertices, and a face
//   naming one of the extra ones set it) and cast the floats to bytes
//   unchecked (undefined above 1, as in files written 0-255).
// - Face corners without a vertex index ("f /1 2 3"): OpenMesh asserts on
//   them and Debian's build keeps its asserts, so they aborted the process,
//   Blender with it. They are not valid OBJ (v, v/vt, v/vt/vn or v//vn).
// Vertices count as OpenMesh counts them: "v" lines that start with three numbers.
struct ObjText {
  std::vector<Eigen::Vector3f> colours;  // one per vertex, or empty when some vertex has none
};

ObjText read_obj_text(const std::string& path) {
  ObjText out;
  bool every_vertex_coloured = true;
  std::ifstream in(path);
  std::string line, keyword, corner;
  for (long number = 1; std::getline(in, line); ++number) {
    if (!obj_statement(line)) continue;
    std::istringstream words(line);
    words >> keyword;
    if (keyword == "v") {
      float x, y, z, r, g, b;
      if (!(words >> x >> y >> z)) continue;  // not a vertex for OpenMesh either
      if (!every_vertex_coloured) continue;
      if (words >> r >> g >> b) {
        out.colours.emplace_back(r, g, b);
      } else {
        every_vertex_coloured = false;
        out.colours = {};
      }
    } else if (keyword == "f") {
      while (words >> corner)
        if (corner[0] == '/')
          throw InputError("'" + path + "' line " + std::to_string(number) + ": the face corner '" + corner +
                           "' has no vertex index");
    }
  }
  return out;
}

}  // namespace

Mesh read_obj(const std::string& path) {
  if (!std::ifstream(path).good()) throw InputError("cannot open '" + path + "'");
  const ObjText text = read_obj_text(path);
  PolyMesh pm;
  pm.request_vertex_status();
  pm.request_face_status();
  pm.request_edge_status();
  pm.request_halfedge_texcoords2D();
  pm.request_face_texture_index();
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::FaceTexCoord;  // colours: read_obj_text
  omerr().disable();  // its per-face complaints would bury our one-line error
  omlog().disable();
  const bool ok = OpenMesh::IO::read_mesh(pm, path, opt);
  omerr().enable();
  if (!ok) throw InputError("'" + path + "' is not a readable OBJ file");

  std::map<int, int> material_of_texture_id;
  MeshBuilder builder;
  for (auto& m : materials_of(pm, std::filesystem::path(path).parent_path(), material_of_texture_id))
    builder.add_material(std::move(m));
  // Keep the file's vertices in order; a copy takes its original's index.
  const std::vector<int> original = original_vertex_of(pm);
  std::vector<int> index(pm.n_vertices());
  int kept = 0;
  for (const auto vh : pm.vertices()) {
    if (original[vh.idx()] != vh.idx()) continue;
    const auto& p = pm.point(vh);
    builder.add_vertex(Vec3(p[0], p[1], p[2]));
    // The file's vertex vh has the file's colour vh, kept to Mesh's 0..1 (a
    // vertex without one makes the builder drop them all).
    if (static_cast<size_t>(vh.idx()) < text.colours.size())
      builder.add_vertex_colour(text.colours[vh.idx()].cast<double>().cwiseMax(0.0).cwiseMin(1.0));
    index[vh.idx()] = kept++;
  }
  const bool has_uvs = opt.check(OpenMesh::IO::Options::FaceTexCoord);
  std::vector<int> corners;
  std::vector<Eigen::Vector2d> uvs;
  for (const auto fh : pm.faces()) {
    corners.clear();
    uvs.clear();
    for (const auto heh : pm.fh_range(fh)) {
      corners.push_back(index[original[pm.to_vertex_handle(heh).idx()]]);
      const auto& uv = pm.texcoord2D(heh);
      uvs.emplace_back(uv[0], uv[1]);
    }
    const auto found = material_of_texture_id.find(pm.texture_index(fh));
    builder.add_polygon(corners, has_uvs ? &uvs : nullptr,
                        found == material_of_texture_id.end() ? -1 : found->second);
  }
  Mesh mesh = builder.finish(has_uvs);
  if (mesh.materials.empty()) mesh.triangle_material.clear();
  return mesh;
}

}  // namespace facerig
