#pragma once
// Images a material paints on the mesh, and looking colours up in them.
#include <cstdint>
#include <string>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

// An RGB image, rows from the top, 8 bits a channel as stored (sRGB-encoded,
// as the paper's colour space expects: no linearisation). Lookups return
// 0..1. Bytes, not floats: a 16k x 16k texture takes 768 MB, not 3 GB, and
// finer levels than 1/255 would not change a colour class.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3
};

// One material's image, or its UDIM tiles: tile 1001 covers UVs 0-1, 1002
// covers u 1-2, 1011 covers v 1-2, and so on. A single image without a tile
// number (udim 0) repeats over the whole UV plane, as renderers do.
struct TextureTile {
  int udim = 0;
  Image image;
};
struct Texture {
  std::vector<TextureTile> tiles;
  bool empty() const { return tiles.empty(); }
};

// Bilinear lookup at (u, v), OpenGL/Blender convention (v = 0 is the image's
// bottom row), wrapping at the edges. Returns false when the UV falls on a
// UDIM tile the texture does not have.
bool sample_texture(const Texture& texture, double u, double v, Vec3& rgb);
Vec3 sample_bilinear(const Image& image, double u, double v);

// Decodes an image file (PNG, JPEG, TGA, BMP ... through stb_image); throws
// InputError with the file name and reason when it cannot.
Image load_image(const std::string& path);

// The texture an image path names: one image, or every existing UDIM tile
// when the path holds "<UDIM>" or a tile number as in face.1001.png. A
// missing or unreadable file gives an empty texture and a line in `problems`.
Texture load_texture(const std::string& path, std::vector<std::string>* problems = nullptr);

// The texture of each material (index = material), read from the materials'
// texture paths. A path holding "<UDIM>" or a tile number as in face.1001.png
// loads every tile that exists. Materials whose image is missing or
// unreadable get an empty texture and a line in `problems` (the mesh still
// has its geometry, so detection goes on without that colour).
std::vector<Texture> load_material_textures(const Mesh& mesh, std::vector<std::string>* problems = nullptr);

}  // namespace facerig
