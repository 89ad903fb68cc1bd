#pragma once
// One expression as data: a named set of controls (presets.hpp reads a
// table of them; the rig is built to pose them without folds).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace facerig {

// A control is a muscle's name (zygomatic_major_L), a muscle's name without
// its side for both sides (zygomatic_major), "jaw" (degrees, positive opens),
// "blink" (both eyes, 0-1), "blink_L" or "blink_R".
struct Preset {
  std::string name;
  std::string about;  // what it is for, one line (optional in the file)
  std::vector<std::pair<std::string, double>> controls;
};

inline constexpr const char* kJawControl = "jaw";
inline constexpr const char* kBlinkControl = "blink";
inline constexpr const char* kBlinkLeftControl = "blink_L";
inline constexpr const char* kBlinkRightControl = "blink_R";
// The jaw control's value (degrees) as the jaw's angle (radians).
inline double jaw_radians(double degrees) { return degrees * M_PI / 180.0; }

}  // namespace facerig
