#include "facerig/obj_reader.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <filesystem>
#include <fstream>
#include <map>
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

}  // namespace

Mesh read_obj(const std::string& path) {
  if (!std::ifstream(path).good()) throw InputError("cannot open '" + path + "'");
  PolyMesh pm;
  pm.request_vertex_status();
  pm.request_face_status();
  pm.request_edge_status();
  pm.request_halfedge_texcoords2D();
  pm.request_face_texture_index();
  pm.request_vertex_colors();
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::FaceTexCoord | OpenMesh::IO::Options::VertexColor;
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
  const bool has_colours = opt.check(OpenMesh::IO::Options::VertexColor);
  for (const auto vh : pm.vertices()) {
    if (original[vh.idx()] != vh.idx()) continue;
    const auto& p = pm.point(vh);
    builder.add_vertex(Vec3(p[0], p[1], p[2]));
    if (has_colours) {
      const auto& c = pm.color(vh);  // OpenMesh stores 0-255
      builder.add_vertex_colour(Vec3(c[0], c[1], c[2]) / 255.0);
    }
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
