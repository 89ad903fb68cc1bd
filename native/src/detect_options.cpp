// Every option by name, for the CLI, the bindings and the JSON report.
#include "facerig/landmarks.hpp"

namespace facerig {

const std::vector<std::pair<const char*, double GeometricOptions::*>>& geometric_option_fields() {
  using O = GeometricOptions;
  static const std::vector<std::pair<const char*, double O::*>> fields = {
      {"eye_seed_x", &O::eye_seed_x},
      {"eye_seed_y", &O::eye_seed_y},
      {"eye_radius", &O::eye_radius},
      {"eye_corner_band", &O::eye_corner_band},
      {"mouth_seed_y", &O::mouth_seed_y},
      {"mouth_radius", &O::mouth_radius},
      {"nose_wing_seed_x", &O::nose_wing_seed_x},
      {"nose_wing_seed_y", &O::nose_wing_seed_y},
      {"nose_wing_radius", &O::nose_wing_radius},
      {"nose_wing_low", &O::nose_wing_low},
      {"nose_wing_high", &O::nose_wing_high},
      {"nose_wing_facing", &O::nose_wing_facing},
      {"ear_radius", &O::ear_radius},
      {"ear_height", &O::ear_height},
      {"ear_height_share", &O::ear_height_share},
      {"ear_top_share", &O::ear_top_share},
      {"ear_min_length", &O::ear_min_length},
      {"hinge_forward", &O::hinge_forward},
      {"hinge_drop", &O::hinge_drop},
      {"hinge_depth", &O::hinge_depth},
      {"candidate_quantile", &O::candidate_quantile},
      {"gaussian_sign_test", &O::gaussian_sign_test},
      {"flat_angle", &O::flat_angle},
      {"eye_quantile", &O::eye_quantile},
      {"merge_distance", &O::merge_distance},
      {"slit_band", &O::slit_band},
      {"slit_gap", &O::slit_gap},
      {"slit_gap_edges", &O::slit_gap_edges},
      {"face_lean_degrees", &O::face_lean_degrees},
      {"max_pitch_degrees", &O::max_pitch_degrees},
      {"noisy_below", &O::noisy_below},
      {"very_noisy_below", &O::very_noisy_below},
      {"denoise_rounds", &O::denoise_rounds},
      {"denoise_rounds_strong", &O::denoise_rounds_strong},
  };
  return fields;
}

const std::vector<std::pair<const char*, double TextureOptions::*>>& texture_option_fields() {
  using O = TextureOptions;
  static const std::vector<std::pair<const char*, double O::*>> fields = {
      {"cheek_x", &O::cheek_x},
      {"cheek_y", &O::cheek_y},
      {"forehead_y", &O::forehead_y},
      {"skin_radius", &O::skin_radius},
      {"lip_radius", &O::lip_radius},
      {"brow_rise", &O::brow_rise},
      {"brow_radius", &O::brow_radius},
      {"brow_clearance", &O::brow_clearance},
      {"class_margin", &O::class_margin},
      {"smooth_rings", &O::smooth_rings},
      {"close_rings", &O::close_rings},
      {"lip_open_rings", &O::lip_open_rings},
      {"brow_open_rings", &O::brow_open_rings},
      {"weak_rings", &O::weak_rings},
      {"end_cap", &O::end_cap},
      {"midline_band", &O::midline_band},
      {"corner_agreement", &O::corner_agreement},
  };
  return fields;
}

namespace {

template <class Options>
bool set_field(Options& options, const std::vector<std::pair<const char*, double Options::*>>& fields,
               const std::string& name, double value) {
  for (const auto& [field, member] : fields)
    if (name == field) {
      options.*member = value;
      return true;
    }
  return false;
}

[[noreturn]] void unknown(const std::string& name) { throw InputError("unknown detection option '" + name + "'"); }

}  // namespace

void set_geometric_option(GeometricOptions& options, const std::string& name, double value) {
  if (!set_field(options, geometric_option_fields(), name, value)) unknown(name);
}

void set_detect_option(DetectOptions& options, const std::string& name, double value) {
  if (!set_field(options.geometric, geometric_option_fields(), name, value) &&
      !set_field(options.texture, texture_option_fields(), name, value))
    unknown(name);
}

}  // namespace facerig
