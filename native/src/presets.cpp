#include "facerig/presets.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace facerig {

std::vector<Preset> parse_presets(const std::string& text) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("presets are not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("presets") || !j["presets"].is_object())
    throw InputError("not a presets table (expected {\"presets\": {\"name\": {\"control\": value, ...}}})");
  std::vector<Preset> out;
  for (const auto& [name, body] : j["presets"].items()) {
    if (!body.is_object()) throw InputError("preset '" + name + "' is not an object of controls");
    Preset p;
    p.name = name;
    for (const auto& [control, value] : body.items()) {
      if (control == "about") {
        if (value.is_string()) p.about = value.get<std::string>();
        continue;
      }
      if (!value.is_number() || !std::isfinite(value.get<double>()))
        throw InputError("preset '" + name + "': control '" + control + "' needs a number");
      p.controls.emplace_back(control, value.get<double>());
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Preset> load_presets(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open presets file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse_presets(text.str());
}

std::vector<Preset> load_presets(const std::vector<std::string>& paths) {
  std::vector<Preset> out;
  for (const std::string& path : paths)
    for (Preset& p : load_presets(path)) out.push_back(std::move(p));
  return out;
}

const Preset* find_preset(const std::vector<Preset>& presets, const std::string& name) {
  for (const Preset& p : presets)
    if (p.name == name) return &p;
  return nullptr;
}

void add_control(Pose& pose, const FaceRig& rig, const std::string& name, double value) {
  pose.contractions.resize(rig.muscles.fields.size(), 0.0);
  if (name == kJawControl) {
    pose.jaw += jaw_radians(value);
  } else if (name == "blink") {
    pose.blink_L += value;
    pose.blink_R += value;
  } else if (name == "blink_L") {
    pose.blink_L += value;
  } else if (name == "blink_R") {
    pose.blink_R += value;
  } else if (const int k = rig.muscle_index(name); k >= 0) {
    pose.contractions[static_cast<size_t>(k)] += value;
  } else {
    const int l = rig.muscle_index(name + "_L"), r = rig.muscle_index(name + "_R");
    if (l < 0 || r < 0)
      throw InputError("no control named '" + name + "' (a muscle, a muscle without _L/_R, jaw, blink, blink_L, blink_R)");
    pose.contractions[static_cast<size_t>(l)] += value;
    pose.contractions[static_cast<size_t>(r)] += value;
  }
}

void add_preset(Pose& pose, const FaceRig& rig, const Preset& preset, double weight) {
  for (const auto& [name, value] : preset.controls) add_control(pose, rig, name, weight * value);
}

Pose preset_pose(const FaceRig& rig, const Preset& preset, double weight) {
  Pose pose;
  pose.contractions.assign(rig.muscles.fields.size(), 0.0);
  add_preset(pose, rig, preset, weight);
  return pose;
}

}  // namespace facerig
