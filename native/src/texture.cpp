#include "facerig/texture.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
#include <stb/stb_image.h>

namespace facerig {
namespace {

// The UDIM tile a UV falls on.
int udim_of(double u, double v) {
  return 1001 + static_cast<int>(std::floor(u)) + 10 * static_cast<int>(std::floor(v));
}

// Where a file name names its tile: "<UDIM>", or the Mari/Blender form
// name.1001.png (tiles start at 1001; "_1000_" in "head_1000_face.png" is
// part of a name, not a tile).
const std::regex& udim_pattern() {
  static const std::regex pattern("<UDIM>|(\\.)(10[0-9][1-9]|10[1-9]0|1[1-9][0-9]{2})(?=\\.)");
  return pattern;
}

}  // namespace

Vec3 sample_bilinear(const Image& image, double u, double v) {
  // Texel centres sit at (i + 0.5) / width; wrap so that a seam at u = 0/1
  // blends the two edges, as a repeating texture does.
  const double x = (u - std::floor(u)) * image.width - 0.5;
  const double y = (1.0 - (v - std::floor(v))) * image.height - 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
  auto texel = [&](int i, int j) -> Vec3 {
    const uint8_t* p = &image.rgb[3 * (static_cast<size_t>(wrap(j, image.height)) * image.width + wrap(i, image.width))];
    return Vec3(double(p[0]), double(p[1]), double(p[2])) / 255.0;
  };
  return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) +
         fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
}

bool sample_texture(const Texture& texture, double u, double v, Vec3& rgb) {
  if (texture.tiles.size() == 1 && texture.tiles[0].udim == 0) {
    rgb = sample_bilinear(texture.tiles[0].image, u, v);
    return true;
  }
  const int tile = udim_of(u, v);
  for (const auto& t : texture.tiles)
    if (t.udim == tile) {
      rgb = sample_bilinear(t.image, u, v);
      return true;
    }
  return false;
}

Image load_image(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data) throw InputError("cannot read image '" + path + "': " + stbi_failure_reason());
  Image image;
  image.width = w;
  image.height = h;
  image.rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
  stbi_image_free(data);
  return image;
}

Texture load_texture(const std::string& path, std::vector<std::string>* problems) {
  Texture texture;
  auto report = [&](const std::string& line) {
    if (problems) problems->push_back(line);
  };
  std::smatch found;
  const std::string file = std::filesystem::path(path).filename().string();
  if (std::regex_search(file, found, udim_pattern())) {
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    const std::string before = file.substr(0, found.position(0) + (found[1].matched ? found[1].length() : 0));
    const std::string after = file.substr(found.position(0) + found.length(0));
    for (int tile = 1001; tile <= 1100; ++tile) {
      const std::filesystem::path candidate = folder / (before + std::to_string(tile) + after);
      if (!std::filesystem::exists(candidate)) continue;
      try {
        texture.tiles.push_back({tile, load_image(candidate.string())});
      } catch (const InputError& e) {
        report(e.what());
      }
    }
    if (texture.empty()) report("no UDIM tile of '" + path + "' exists");
    return texture;
  }
  if (!std::filesystem::exists(path)) {
    report("the image '" + path + "' does not exist");
    return texture;
  }
  try {
    texture.tiles.push_back({0, load_image(path)});
  } catch (const InputError& e) {
    report(e.what());
  }
  return texture;
}

std::vector<Texture> load_material_textures(const Mesh& mesh, std::vector<std::string>* problems) {
  std::vector<Texture> textures(mesh.materials.size());
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    const std::string& path = mesh.materials[m].texture_path;
    if (path.empty()) continue;
    std::vector<std::string> own;
    textures[m] = load_texture(path, &own);
    for (const auto& line : own)
      if (problems) problems->push_back("material '" + mesh.materials[m].name + "': " + line);
  }
  return textures;
}

}  // namespace facerig
