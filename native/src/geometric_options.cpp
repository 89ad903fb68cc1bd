#include "facerig/landmarks.hpp"

namespace facerig {

const std::vector<std::pair<const char*, double GeometricOptions::*>>& geometric_option_fields() {
  using O = GeometricOptions;
  static const std::vector<std::pair<const char*, double O::*>> fields = {
      {"eye_seed_x", &O::eye_seed_x},
      {"eye_seed_y", &O::eye_seed_y},
      {"eye_radius", &O::eye_radius},
      {"mouth_seed_y", &O::mouth_seed_y},
      {"mouth_radius", &O::mouth_radius},
      {"nose_wing_seed_x", &O::nose_wing_seed_x},
      {"nose_wing_seed_y", &O::nose_wing_seed_y},
      {"nose_wing_radius", &O::nose_wing_radius},
      {"nose_wing_low", &O::nose_wing_low},
      {"nose_wing_high", &O::nose_wing_high},
      {"nose_wing_rim", &O::nose_wing_rim},
      {"ear_radius", &O::ear_radius},
      {"ear_height", &O::ear_height},
      {"ear_height_share", &O::ear_height_share},
      {"ear_min_length", &O::ear_min_length},
      {"hinge_forward", &O::hinge_forward},
      {"hinge_drop", &O::hinge_drop},
      {"candidate_quantile", &O::candidate_quantile},
      {"gaussian_sign_test", &O::gaussian_sign_test},
      {"flat_angle", &O::flat_angle},
      {"eye_quantile", &O::eye_quantile},
      {"merge_distance", &O::merge_distance},
      {"slit_band", &O::slit_band},
      {"slit_gap", &O::slit_gap},
      {"face_lean_degrees", &O::face_lean_degrees},
      {"max_pitch_degrees", &O::max_pitch_degrees},
  };
  return fields;
}

void set_geometric_option(GeometricOptions& options, const std::string& name, double value) {
  for (const auto& [field, member] : geometric_option_fields())
    if (name == field) {
      options.*member = value;
      return;
    }
  throw InputError("unknown detection option '" + name + "'");
}

}  // namespace facerig
