#pragma once
// Expressions as data: named sets of controls, read from an editable JSON
// table (native/data/presets.json is the one that ships).
#include <string>
#include <utility>
#include <vector>

#include "facerig/face_rig.hpp"
#include "facerig/preset.hpp"

namespace facerig {

// {"presets": {"smile": {"about": "...", "zygomatic_major": 1.0, ...}, ...}}
// in the file's order. Throws InputError on text that is not such a table.
std::vector<Preset> parse_presets(const std::string& json_text);
std::vector<Preset> load_presets(const std::string& path);
// The presets of several files, one after another (a rig built for the
// presets and the ARKit shapes).
std::vector<Preset> load_presets(const std::vector<std::string>& paths);

// The preset of that name, or null.
const Preset* find_preset(const std::vector<Preset>& presets, const std::string& name);

// Adds value to the control `name` of the pose (sized for the rig first).
// Throws InputError naming the control when the rig has no such control.
void add_control(Pose& pose, const FaceRig& rig, const std::string& name, double value);

// Adds the preset's controls times `weight` to the pose (presets mix by adding).
void add_preset(Pose& pose, const FaceRig& rig, const Preset& preset, double weight = 1.0);

// The pose of a preset at `weight` (1: as written; 0.5 halfway from neutral).
Pose preset_pose(const FaceRig& rig, const Preset& preset, double weight = 1.0);

}  // namespace facerig
