// facerig: the command-line face rigger.
//   facerig detect MESH.obj -o OUT.json [--up x,y,z] [--front x,y,z] [--texture-models M.json]
//   facerig train-texture MESH.obj LABELS [MESH.obj LABELS ...] -o MODELS.json
// Exit codes: 0 done, 1 bad input (one line on stderr), 2 bad usage.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "facerig/landmarks.hpp"
#include "facerig/landmarks_json.hpp"
#include "facerig/obj_reader.hpp"
#include "facerig/texture_training.hpp"

namespace {

constexpr const char* kUsage =
    "usage: facerig detect MESH.obj -o OUT.json [--up x,y,z] [--front x,y,z] [--texture-models M.json]\n"
    "  detect   find the facial landmarks of a head mesh and write them as JSON\n"
    "           (colour from the images of the OBJ's MTL materials, or its vertex colours)\n"
    "  --up, --front     optional axis hints in the file's coordinates (default: detected)\n"
    "  --texture-models  lip and brow colour models from train-texture (default: built in)\n"
    "       facerig train-texture MESH.obj LABELS [MESH.obj LABELS ...] -o MODELS.json\n"
    "  train-texture  fit the lip and brow colour models to labelled heads; LABELS is an image in\n"
    "           the texture's UV space (red = lips, green = brows) or JSON {\"lips\": [vertex...], \"brows\": [...]}\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

facerig::Vec3 parse_vector(const std::string& flag, const std::string& text) {
  std::stringstream ss(text);
  facerig::Vec3 v;
  char comma1 = 0, comma2 = 0;
  if (!(ss >> v.x() >> comma1 >> v.y() >> comma2 >> v.z()) || comma1 != ',' || comma2 != ',' || v.norm() == 0)
    throw UsageError(flag + " takes a non-zero vector x,y,z, not '" + text + "'");
  return v;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw facerig::InputError("cannot open '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Textures of a mesh read from a file, with the problems reported on stderr.
std::vector<facerig::Texture> textures_of(const facerig::Mesh& mesh) {
  std::vector<std::string> problems;
  std::vector<facerig::Texture> textures = facerig::load_material_textures(mesh, &problems);
  for (const auto& p : problems) std::cerr << "facerig: warning: " << p << "\n";
  return textures;
}

int detect(const std::vector<std::string>& args) {
  std::string mesh_path, out_path;
  facerig::DetectOptions options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-o" || a == "--output") out_path = value();
    else if (a == "--up") options.frame.up_hint = parse_vector(a, value());
    else if (a == "--front") options.frame.front_hint = parse_vector(a, value());
    else if (a == "--texture-models") options.texture_models = facerig::texture_models_from_json(read_text(value()));
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option " + a);
    else if (mesh_path.empty()) mesh_path = a;
    else throw UsageError("one mesh at a time (got '" + mesh_path + "' and '" + a + "')");
  }
  if (mesh_path.empty() || out_path.empty()) throw UsageError("detect needs MESH.obj and -o OUT.json");
  const facerig::Mesh mesh = facerig::read_obj(mesh_path);
  const facerig::Detection d = facerig::detect_landmarks(mesh, options, textures_of(mesh));
  std::ofstream out(out_path);
  if (!out) throw facerig::InputError("cannot write '" + out_path + "'");
  out << facerig::detection_to_json(d, std::filesystem::path(mesh_path).filename().string(), "as in the file")
      << "\n";
  return 0;
}

int train_texture(const std::vector<std::string>& args) {
  std::string out_path;
  std::vector<std::string> files;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-o" || args[i] == "--output") {
      if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
      out_path = args[++i];
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw UsageError("unknown option " + args[i]);
    } else {
      files.push_back(args[i]);
    }
  }
  if (out_path.empty() || files.empty() || files.size() % 2)
    throw UsageError("train-texture needs pairs of MESH.obj LABELS and -o MODELS.json");
  std::vector<facerig::LabelledHead> heads;
  for (size_t i = 0; i < files.size(); i += 2) {
    facerig::LabelledHead h;
    h.name = files[i];
    h.mesh = facerig::read_obj(files[i]);
    h.textures = textures_of(h.mesh);
    const std::string& labels = files[i + 1];
    if (std::filesystem::path(labels).extension() == ".json")
      facerig::labels_from_json(read_text(labels), h.mesh.vertices.rows(), h.lips, h.brows);
    else
      facerig::labels_from_mask(h.mesh, h.textures, facerig::load_image(labels), h.lips, h.brows);
    heads.push_back(std::move(h));
  }
  const facerig::TextureModels models = facerig::train_texture_models(heads);
  std::ofstream out(out_path);
  if (!out) throw facerig::InputError("cannot write '" + out_path + "'");
  out << facerig::texture_models_to_json(models) << "\n";
  std::cerr << "facerig: lips from " << models.lips.samples << " vertices, brows from " << models.brows.samples
            << " vertices -> " << out_path << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "-h" || args[0] == "--help") {
      std::cout << kUsage;
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "detect") return detect({args.begin() + 1, args.end()});
    if (args[0] == "train-texture") return train_texture({args.begin() + 1, args.end()});
    throw UsageError("unknown command '" + args[0] + "'");
  } catch (const UsageError& e) {
    std::cerr << "facerig: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const facerig::InputError& e) {
    std::cerr << "facerig: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "facerig: internal error: " << e.what() << "\n";
    return 3;
  }
}
