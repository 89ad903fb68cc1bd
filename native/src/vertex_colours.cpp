#include "facerig/vertex_colours.hpp"

namespace facerig {

VertexColours vertex_colours(const Mesh& mesh, const Topology& topo, const std::vector<Texture>& textures) {
  const Eigen::Index n = mesh.vertices.rows();
  VertexColours out;
  out.rgb = Points::Zero(n, 3);
  out.valid.assign(static_cast<size_t>(n), 0);
  std::vector<int> count(static_cast<size_t>(n), 0);
  const bool uvs = mesh.corner_uvs.rows() == 3 * mesh.triangles.rows();
  bool textured = false;
  if (uvs && !mesh.triangle_material.empty()) {
    Vec3 rgb;
    for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
      const int m = mesh.triangle_material[t];
      if (m < 0 || m >= static_cast<int>(textures.size()) || textures[m].empty()) continue;
      for (int c = 0; c < 3; ++c) {
        const auto uv = mesh.corner_uvs.row(3 * t + c);
        if (!sample_texture(textures[m], uv(0), uv(1), rgb)) continue;
        const int v = topo.representative[mesh.triangles(t, c)];
        out.rgb.row(v) += rgb.transpose();
        ++count[v];
      }
    }
    for (Eigen::Index v = 0; v < n; ++v)
      if (count[v]) {
        out.rgb.row(v) /= count[v];
        out.valid[v] = 1;
        textured = true;
      }
  }
  const bool painted = mesh.vertex_colours.rows() == n;
  for (Eigen::Index v = 0; v < n; ++v) {
    const int r = topo.representative[v];
    if (out.valid[r]) {
      out.rgb.row(v) = out.rgb.row(r);
      out.valid[v] = 1;
    } else if (painted) {
      out.rgb.row(v) = mesh.vertex_colours.row(v).cwiseMax(0.0).cwiseMin(1.0);
      out.valid[v] = 1;
    }
  }
  if (textured) {
    out.source = "texture";
  } else if (painted) {
    out.source = "vertex colours";
  } else if (!uvs) {
    out.missing_reason = "the mesh has no UVs and no vertex colours";
  } else {
    out.missing_reason = "no material of the mesh has a readable image and the mesh has no vertex colours";
  }
  return out;
}

VertexColours smooth_colours(const Topology& topo, VertexColours c, int rings) {
  for (int r = 0; r < rings; ++r) {
    Points next = c.rgb;
    for (int v = 0; v < topo.vertex_count(); ++v) {
      if (!c.valid[v] || topo.representative[v] != v) continue;
      Vec3 sum = c.rgb.row(v).transpose();
      int n = 1;
      topo.for_each_neighbour(v, [&](int w) {
        if (!c.valid[w]) return;
        sum += c.rgb.row(w).transpose();
        ++n;
      });
      next.row(v) = (sum / n).transpose();
    }
    for (int v = 0; v < topo.vertex_count(); ++v) next.row(v) = next.row(topo.representative[v]);
    c.rgb = std::move(next);
  }
  return c;
}

}  // namespace facerig
