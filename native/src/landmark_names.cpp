#include <cstring>

#include "facerig/landmarks.hpp"

namespace facerig {
namespace {
constexpr const char* kNames[kLandmarkCount] = {
    "mouth_corner_L", "mouth_corner_R", "eye_outer_L", "eye_outer_R", "eye_inner_L", "eye_inner_R",
    "nose_tip", "nose_wing_L", "nose_wing_R", "ear_root_L", "ear_root_R", "jaw_hinge_L", "jaw_hinge_R",
    "brow_inner_L", "brow_inner_R", "brow_outer_L", "brow_outer_R", "lip_upper_center", "lip_lower_center",
    "lip_corner_L", "lip_corner_R"};
}  // namespace

const char* landmark_name(Landmark l) { return kNames[static_cast<int>(l)]; }

std::optional<Landmark> landmark_from_name(const std::string& name) {
  for (int i = 0; i < kLandmarkCount; ++i)
    if (name == kNames[i]) return static_cast<Landmark>(i);
  return std::nullopt;
}

}  // namespace facerig
