#pragma once
// Training the lip and brow colour models from examples (paper section 1.2:
// "segment the lips or brows of some faces into a training set").
#include <string>
#include <vector>

#include "facerig/landmarks.hpp"

namespace facerig {

// One example: a head, its images, and which of its vertices are lips and
// which are brows (masks over its vertices).
struct LabelledHead {
  std::string name;  // for messages
  Mesh mesh;
  std::vector<Texture> textures;
  std::vector<char> lips, brows;
};

// Labels from an image in the UV space of the head's textures: a vertex is
// lips where the image's red channel is above one half at one of its
// corners, brows where the green one is. Only triangles of textured
// materials (all triangles when the mesh has no materials) are read, so a
// mask drawn over the face texture does not also label the eyes' UVs.
// Throws InputError when the mesh has no UVs.
void labels_from_mask(const Mesh& mesh, const std::vector<Texture>& textures, const Image& mask,
                      std::vector<char>& lips, std::vector<char>& brows);

// Labels from JSON text {"lips": [vertex, ...], "brows": [vertex, ...]}.
void labels_from_json(const std::string& text, Eigen::Index vertex_count, std::vector<char>& lips,
                      std::vector<char>& brows);

// Detects each head (for its frame and its own skin colour), turns the
// colours of its labelled vertices into skin-relative colour and fits one
// Gaussian per class over all the heads. Throws InputError when a head has
// no colour or a class gets fewer than 20 samples.
TextureModels train_texture_models(const std::vector<LabelledHead>& heads, const DetectOptions& options = {});

}  // namespace facerig
