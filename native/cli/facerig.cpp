// facerig: the command-line face rigger.
//   facerig detect MESH.obj -o OUT.json [--up x,y,z] [--front x,y,z] [--texture-models M.json]
//   facerig train-texture MESH.obj LABELS [MESH.obj LABELS ...] -o MODELS.json
//   facerig rig MESH.obj -o RIG.json [detect's options]
//   facerig pose MESH.obj --rig RIG.json [--expression NAME[=W]] [--set CONTROL=V] -o POSED.obj
// Exit codes: 0 done, 1 bad input (one line on stderr), 2 bad usage.
#include <cmath>
#include <cstdio>
#include <optional>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "facerig/landmarks.hpp"
#include "facerig/landmarks_json.hpp"
#include "facerig/obj_reader.hpp"
#include "facerig/obj_writer.hpp"
#include "facerig/presets.hpp"
#include "facerig/rig_json.hpp"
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
    "           the texture's UV space (red = lips, green = brows) or JSON {\"lips\": [vertex...], \"brows\": [...]}\n"
    "       facerig rig MESH.obj -o RIG.json [--up x,y,z] [--front x,y,z] [--texture-models M.json]\n"
    "                   [--presets P.json]...\n"
    "  rig      detect the landmarks and build the muscle rig: every muscle with its parameters, the jaw's\n"
    "           axis and weights, the eyelids' pivots and turns (JSON; edit it and pose with it); the\n"
    "           muscles are made to pose the expressions of every P.json given (default: the shipped\n"
    "           table; name native/data/arkit.json too for its ARKit shapes) without folds\n"
    "       facerig pose MESH.obj --rig RIG.json [--presets P.json] [--expression NAME[=WEIGHT]]...\n"
    "                    [--set CONTROL=VALUE]... -o POSED.obj\n"
    "  pose     pose the head with its rig and write it as OBJ (everything but the positions kept);\n"
    "           presets from P.json (default: the shipped table), controls: a muscle (zygomatic_major_L),\n"
    "           a muscle for both sides (zygomatic_major), jaw (degrees), blink, blink_L, blink_R\n";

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

// One mesh, -o and the flags `extra` knows (it returns false for others),
// in any order.
struct Command {
  std::string mesh_path, out_path;
};

template <class Extra>
Command parse_command(const std::string& name, const std::vector<std::string>& args, Extra&& extra) {
  Command c;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-o" || a == "--output") c.out_path = value();
    else if (extra(a, value)) continue;
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option " + a);
    else if (c.mesh_path.empty()) c.mesh_path = a;
    else throw UsageError("one mesh at a time (got '" + c.mesh_path + "' and '" + a + "')");
  }
  if (c.mesh_path.empty() || c.out_path.empty()) throw UsageError(name + " needs MESH.obj and -o OUTPUT");
  return c;
}

// detect's own flags.
template <class Value>
bool detect_flag(const std::string& a, Value& value, facerig::DetectOptions& options) {
  if (a == "--up") options.frame.up_hint = parse_vector(a, value());
  else if (a == "--front") options.frame.front_hint = parse_vector(a, value());
  else if (a == "--texture-models") options.texture_models = facerig::texture_models_from_json(read_text(value()));
  else return false;
  return true;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out || !(out << text << "\n")) throw facerig::InputError("cannot write '" + path + "'");
}

int detect(const std::vector<std::string>& args) {
  facerig::DetectOptions options;
  const Command c = parse_command("detect", args, [&](const std::string& a, auto& value) {
    return detect_flag(a, value, options);
  });
  const facerig::Mesh mesh = facerig::read_obj(c.mesh_path);
  const facerig::Detection d = facerig::detect_landmarks(mesh, options, textures_of(mesh));
  write_text(c.out_path,
             facerig::detection_to_json(d, std::filesystem::path(c.mesh_path).filename().string(), "as in the file"));
  return 0;
}

int rig(const std::vector<std::string>& args) {
  facerig::DetectOptions options;
  std::vector<std::string> presets_paths;
  const Command c = parse_command("rig", args, [&](const std::string& a, auto& value) {
    if (a != "--presets") return detect_flag(a, value, options);
    presets_paths.push_back(value());
    return true;
  });
  if (presets_paths.empty()) presets_paths.push_back(FACERIG_PRESETS_FILE);
  const facerig::Mesh mesh = facerig::read_obj(c.mesh_path);
  facerig::RigOptions rig_options;
  rig_options.expressions = facerig::load_presets(presets_paths);
  const facerig::Detection d = facerig::detect_landmarks(mesh, options, textures_of(mesh));
  const facerig::FaceRig r = facerig::build_face_rig(mesh, d, rig_options);
  for (const std::string& n : r.notes) std::cerr << "facerig: note: " << n << "\n";
  write_text(c.out_path, facerig::rig_to_json(r));
  return 0;
}

// "name=value" -> (name, value); without "=", `fallback`.
std::pair<std::string, double> assignment(const std::string& flag, const std::string& text, std::optional<double> fallback) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos) {
    if (!fallback) throw UsageError(flag + " takes NAME=VALUE, not '" + text + "'");
    return {text, *fallback};
  }
  try {
    size_t used = 0;
    const double v = std::stod(text.substr(eq + 1), &used);
    if (used == text.size() - eq - 1 && std::isfinite(v)) return {text.substr(0, eq), v};
  } catch (const std::exception&) {
  }
  throw UsageError(flag + ": '" + text.substr(eq + 1) + "' is not a number");
}

int pose(const std::vector<std::string>& args) {
  std::string rig_path, presets_path = FACERIG_PRESETS_FILE;
  std::vector<std::pair<std::string, double>> expressions, controls;
  const Command c = parse_command("pose", args, [&](const std::string& a, auto& value) {
    if (a == "--rig") rig_path = value();
    else if (a == "--presets") presets_path = value();
    else if (a == "--expression") expressions.push_back(assignment(a, value(), 1.0));
    else if (a == "--set") controls.push_back(assignment(a, value(), std::nullopt));
    else return false;
    return true;
  });
  if (rig_path.empty()) throw UsageError("pose needs --rig RIG.json (from facerig rig)");
  const facerig::Mesh mesh = facerig::read_obj(c.mesh_path);
  const facerig::FaceRig r = facerig::rig_from_json(read_text(rig_path), mesh);
  facerig::Pose p;
  p.contractions.assign(r.muscles.fields.size(), 0.0);
  if (!expressions.empty()) {
    const std::vector<facerig::Preset> presets = facerig::load_presets(presets_path);
    for (const auto& [name, weight] : expressions) {
      const facerig::Preset* preset = facerig::find_preset(presets, name);
      if (!preset) throw facerig::InputError("no expression '" + name + "' in " + presets_path);
      facerig::add_preset(p, r, *preset, weight);
    }
  }
  for (const auto& [control, value] : controls) facerig::add_control(p, r, control, value);
  facerig::write_obj_with_positions(c.mesh_path, facerig::evaluate(r, mesh.vertices, p), c.out_path);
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
    if (args[0] == "rig") return rig({args.begin() + 1, args.end()});
    if (args[0] == "pose") return pose({args.begin() + 1, args.end()});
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
