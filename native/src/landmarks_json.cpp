#include "facerig/landmarks_json.hpp"

#include <nlohmann/json.hpp>

namespace facerig {
namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string detection_to_json(const Detection& d, const std::string& mesh_name, const std::string& units) {
  nlohmann::ordered_json j;
  j["mesh"] = mesh_name;
  j["units"] = units;
  auto& lm = j["landmarks"];
  auto& reasons = j["reasons"];
  reasons = nlohmann::ordered_json::object();
  for (int i = 0; i < kLandmarkCount; ++i) {
    const auto& p = d.landmarks.points[i];
    const char* name = landmark_name(static_cast<Landmark>(i));
    if (p.found) {
      lm[name] = {{"xyz", vec(p.position)}, {"vertex", p.vertex}, {"confidence", p.confidence}};
    } else {
      lm[name] = nullptr;
      reasons[name] = p.reason;
    }
  }
  const HeadFrame& f = d.analysis.frame;
  j["frame"] = {{"left", vec(f.left)}, {"up", vec(f.up)}, {"front", vec(f.front)}, {"nose_tip", vec(f.nose)},
                {"width", f.width}, {"height", f.height}, {"depth", f.depth},
                {"symmetry_error", f.symmetry_error}, {"nose_prominence", f.nose_prominence},
                {"up_from", f.up_from}, {"front_from", f.front_from}};
  j["noise"] = {{"bending_correlation", d.bending_correlation}, {"smoothing_rounds", d.smoothing_rounds}};
  j["colour"] = d.colours.any() ? nlohmann::ordered_json(d.colours.source) : nlohmann::ordered_json(nullptr);
  auto& t = j["timings_ms"];
  for (const auto& [stage, ms] : d.timings_ms) t[stage] = ms;
  return j.dump(1);
}

}  // namespace facerig
