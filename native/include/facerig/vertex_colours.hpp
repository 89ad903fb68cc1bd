#pragma once
// The colour of each vertex (paper section 1.2: "the texture colour of the
// vertex, from its texture coordinates").
#include <string>
#include <vector>

#include "facerig/mesh.hpp"
#include "facerig/texture.hpp"
#include "facerig/topology.hpp"

namespace facerig {

struct VertexColours {
  Points rgb;               // V x 3, 0..1; meaningful where valid
  std::vector<char> valid;  // the vertex got a colour
  std::string source;       // "texture", "vertex colours", or empty when no vertex has a colour
  std::string missing_reason;  // why no vertex has a colour, when source is empty
  bool any() const { return !source.empty(); }
};

// Looks every corner's UV up in the texture of its triangle's material
// (textures[material], bilinear, UDIM tiles) and averages the corners that
// meet at each welded vertex, so a vertex on a UV seam or a material border
// gets the mean of its sides. Vertices without a textured corner take the
// mesh's vertex colours when it has them.
VertexColours vertex_colours(const Mesh& mesh, const Topology& topo, const std::vector<Texture>& textures);

// The colours averaged with their one-ring neighbours, `rings` times (only
// vertices with a colour take part). Texel noise, skin pores and JPEG blocks
// shrink by about the square root of the ring's size, while lips and brows,
// many rings across, keep their shape.
VertexColours smooth_colours(const Topology& topo, VertexColours colours, int rings);

}  // namespace facerig
