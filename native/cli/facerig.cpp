// facerig: the command-line face rigger.
//   facerig detect MESH.obj -o OUT.json [--up x,y,z] [--front x,y,z] [--texture-models M.json]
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

namespace {

constexpr const char* kUsage =
    "usage: facerig detect MESH.obj -o OUT.json [--up x,y,z] [--front x,y,z] [--texture-models M.json]\n"
    "  detect   find the facial landmarks of a head mesh and write them as JSON\n"
    "           (colour from the images of the OBJ's MTL materials, or its vertex colours)\n"
    "  --up, --front     optional axis hints in the file's coordinates (default: detected)\n"
    "  --texture-models  lip and brow colour models from train-texture (default: built in)\n";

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
  std::vector<std::string> problems;
  const std::vector<facerig::Texture> textures = facerig::load_material_textures(mesh, &problems);
  for (const auto& p : problems) std::cerr << "facerig: warning: " << p << "\n";
  const facerig::Detection d = facerig::detect_landmarks(mesh, options, textures);
  std::ofstream out(out_path);
  if (!out) throw facerig::InputError("cannot write '" + out_path + "'");
  out << facerig::detection_to_json(d, std::filesystem::path(mesh_path).filename().string(), "as in the file")
      << "\n";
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
