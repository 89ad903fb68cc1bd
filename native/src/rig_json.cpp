#include "facerig/rig_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace facerig {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormat = "facerig-rig";
constexpr double kDeg = M_PI / 180.0;

Json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vec(const Json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }
Json vecs(const std::vector<Vec3>& v) {
  Json out = Json::array();
  for (const Vec3& p : v) out.push_back(vec(p));
  return out;
}

Json linear_json(const LinearMuscle& m) {
  Json j = {{"name", m.name},
            {"type", "linear"},
            {"origin", vec(m.origin)},
            {"insertion", vec(m.insertion)},
            {"zone_angle_degrees", m.zone_angle / kDeg},
            {"falloff_start", m.falloff_start},
            {"falloff_end", m.falloff_end},
            {"strength", m.strength},
            {"along_skin", m.along_skin}};
  if (m.bound_normal.squaredNorm() > 0)
    j["bound"] = {{"point", vec(m.bound_point)}, {"normal", vec(m.bound_normal)}, {"across", vec(m.bound_across)},
                  {"half", m.bound_half}, {"margin", m.bound_margin}, {"band", m.bound_band}};
  return j;
}

Json sphincter_json(const SphincterMuscle& m) {
  Json j = {{"name", m.name},  {"type", "sphincter"}, {"centre", vec(m.centre)}, {"axis_x", vec(m.axis_x)},
            {"axis_y", vec(m.axis_y)}, {"lx", m.lx}, {"ly", m.ly}, {"depth", m.depth}, {"strength", m.strength}};
  if (m.protrusion > 0) j["protrusion"] = {{"length", m.protrusion}, {"forward", vec(m.forward)}};
  return j;
}

Json eyelid_json(const Eyelid& e) {
  return {{"centre", vec(e.centre)},       {"axis", vec(e.axis)},         {"radius", e.radius},
          {"centre_from", e.centre_from},  {"eyeball_parts", e.eyeball_parts},
          {"vertices", e.vertices},        {"turn_radians", e.turn},      {"stretch", e.stretch}, {"slide", e.slide},
          {"widen_turn_radians", e.widen_turn},
          {"path_knots", e.path_knots},    {"path_vertices", e.path_vertices},
          {"path_offsets", vecs(e.path_offsets)},
          {"hold_vertices", e.hold_vertices}, {"hold", e.hold},
          {"upper_rim", e.upper_rim},
          {"lower_rim", e.lower_rim},      {"note", e.note}};
}

Eyelid eyelid_from(const Json& j) {
  Eyelid e;
  e.centre = vec(j.at("centre"));
  e.axis = vec(j.at("axis"));
  e.radius = j.at("radius").get<double>();
  e.centre_from = j.value("centre_from", "");
  e.eyeball_parts = j.at("eyeball_parts").get<std::vector<int>>();
  e.vertices = j.at("vertices").get<std::vector<int>>();
  e.turn = j.at("turn_radians").get<std::vector<double>>();
  e.stretch = j.at("stretch").get<std::vector<double>>();
  // (rigs written before lids slid along the axis have none)
  e.slide = j.contains("slide") ? j.at("slide").get<std::vector<double>>() : std::vector<double>(e.vertices.size(), 0.0);
  // (optional: older rigs widen by the full blink's turns)
  if (j.contains("widen_turn_radians")) e.widen_turn = j.at("widen_turn_radians").get<std::vector<double>>();
  // (optional: older rigs' lids go straight their way)
  if (j.contains("path_vertices")) {
    e.path_knots = j.value("path_knots", kOldPathKnots);
    e.path_vertices = j.at("path_vertices").get<std::vector<int>>();
    for (const Json& p : j.at("path_offsets")) e.path_offsets.push_back(vec(p));
  }
  // (nor did rigs written before a blink held back the muscles' pull)
  if (j.contains("hold_vertices")) {
    e.hold_vertices = j.at("hold_vertices").get<std::vector<int>>();
    e.hold = j.at("hold").get<std::vector<double>>();
  }
  e.upper_rim = j.at("upper_rim").get<std::vector<int>>();
  e.lower_rim = j.at("lower_rim").get<std::vector<int>>();
  e.note = j.value("note", "");
  return e;
}

// Every index in range and one value per vertex listed, or the file is not this mesh's.
void check_indices(const std::vector<int>& idx, size_t values, int n, const char* what) {
  if (idx.size() != values) throw InputError(std::string("rig file: ") + what + " has a value count unlike its vertex count");
  for (int v : idx)
    if (v < 0 || v >= n) throw InputError(std::string("rig file: ") + what + " names a vertex the mesh does not have");
}

}  // namespace

std::string rig_to_json(const FaceRig& rig) {
  Json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["vertex_count"] = rig.vertex_count;
  const HeadFrame& f = rig.frame;
  j["frame"] = {{"left", vec(f.left)}, {"up", vec(f.up)}, {"front", vec(f.front)}, {"nose_tip", vec(f.nose)},
                {"width", f.width}};
  Json points = Json::object();
  for (int i = 0; i < kLandmarkCount; ++i) {
    const LandmarkPoint& p = rig.landmarks.points[static_cast<size_t>(i)];
    points[landmark_name(static_cast<Landmark>(i))] = p.found ? vec(p.position) : Json(nullptr);
  }
  j["landmarks"] = points;
  Json muscles = Json::array();
  for (const LinearMuscle& m : rig.muscles.muscles.linear) muscles.push_back(linear_json(m));
  for (const SphincterMuscle& m : rig.muscles.muscles.sphincters) muscles.push_back(sphincter_json(m));
  j["muscles"] = muscles;
  // (arrays, in order: the unfolding goes set by set, muscle by muscle)
  Json together = Json::array();
  for (const Preset& p : rig.muscles.together) {
    Json contracted = Json::array(), set = {{"expression", p.name}};
    for (const auto& [name, value] : p.controls)
      if (name == kJawControl || name == kBlinkLeftControl || name == kBlinkRightControl) set[name] = value;
      else contracted.push_back({name, value});
    set["muscles"] = contracted;
    together.push_back(set);
  }
  j["muscles_together"] = together;
  const JawRig& jaw = rig.jaw;
  j["jaw"] = {{"hinge_L", vec(jaw.hinge_L)}, {"hinge_R", vec(jaw.hinge_R)}, {"axis", vec(jaw.axis)},
              {"cut_normal", vec(jaw.cut_normal)}, {"vertices", jaw.vertices}, {"weights", jaw.weights}};
  j["eyelids"] = {{"L", eyelid_json(rig.eyelids.left)}, {"R", eyelid_json(rig.eyelids.right)}};
  j["followers"] = {{"vertices", rig.followers.vertices}, {"anchors", rig.followers.anchors}};
  j["notes"] = rig.notes;
  return j.dump(1);
}

FaceRig rig_from_json(const std::string& text, const Mesh& mesh) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("rig file is not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw InputError(std::string("not a rig file (expected \"format\": \"") + kFormat + "\")");
  const int n = static_cast<int>(mesh.vertices.rows());
  FaceRig rig;
  try {
    rig.vertex_count = j.at("vertex_count").get<int>();
    if (rig.vertex_count != n)
      throw InputError("the rig file is for a mesh of " + std::to_string(rig.vertex_count) + " vertices, this one has " +
                       std::to_string(n));
    const Json& f = j.at("frame");
    rig.frame.left = vec(f.at("left"));
    rig.frame.up = vec(f.at("up"));
    rig.frame.front = vec(f.at("front"));
    rig.frame.nose = vec(f.at("nose_tip"));
    rig.frame.width = f.at("width").get<double>();
    for (const auto& [name, p] : j.at("landmarks").items()) {
      const auto k = landmark_from_name(name);
      if (!k || p.is_null()) continue;
      auto& point = rig.landmarks[*k];
      point.found = true;
      point.position = vec(p);
    }
    for (const Json& m : j.at("muscles")) {
      const std::string type = m.at("type").get<std::string>();
      if (type == "linear") {
        LinearMuscle l;
        l.name = m.at("name").get<std::string>();
        l.origin = vec(m.at("origin"));
        l.insertion = vec(m.at("insertion"));
        l.zone_angle = m.at("zone_angle_degrees").get<double>() * kDeg;
        l.falloff_start = m.at("falloff_start").get<double>();
        l.falloff_end = m.at("falloff_end").get<double>();
        l.strength = m.at("strength").get<double>();
        // (a rig written before muscles could pull along the skin has none that does)
        l.along_skin = m.value("along_skin", 0.0);
        if (m.contains("bound")) {
          const Json& b = m.at("bound");
          l.bound_point = vec(b.at("point"));
          l.bound_normal = vec(b.at("normal"));
          l.bound_across = vec(b.at("across"));
          l.bound_half = b.at("half").get<double>();
          l.bound_margin = b.at("margin").get<double>();
          l.bound_band = b.value("band", 0.0);  // (a rig written before the pull faded out past the bound cuts off there)
        }
        rig.muscles.muscles.linear.push_back(l);
      } else if (type == "sphincter") {
        SphincterMuscle s;
        s.name = m.at("name").get<std::string>();
        s.centre = vec(m.at("centre"));
        s.axis_x = vec(m.at("axis_x")).normalized();
        s.axis_y = vec(m.at("axis_y")).normalized();
        s.lx = m.at("lx").get<double>();
        s.ly = m.at("ly").get<double>();
        s.depth = m.at("depth").get<double>();
        s.strength = m.at("strength").get<double>();
        // (a rig written before sphincters could purse the lips has none that does)
        if (m.contains("protrusion")) {
          s.protrusion = m.at("protrusion").at("length").get<double>();
          s.forward = vec(m.at("protrusion").at("forward"));
        }
        rig.muscles.muscles.sphincters.push_back(s);
      } else {
        throw InputError("rig file: muscle type '" + type + "' is neither linear nor sphincter");
      }
    }
    // (optional: rigs written before expressions were unfolded have none)
    for (const Json& t : j.value("muscles_together", Json::array())) {
      Preset p;
      p.name = t.at("expression").get<std::string>();
      for (const Json& c : t.at("muscles")) p.controls.emplace_back(c.at(0).get<std::string>(), c.at(1).get<double>());
      for (const char* after : {kJawControl, kBlinkLeftControl, kBlinkRightControl})
        if (t.contains(after)) p.controls.emplace_back(after, t.at(after).get<double>());
      rig.muscles.together.push_back(std::move(p));
    }
    const Json& jaw = j.at("jaw");
    rig.jaw.hinge_L = vec(jaw.at("hinge_L"));
    rig.jaw.hinge_R = vec(jaw.at("hinge_R"));
    rig.jaw.axis = vec(jaw.at("axis")).normalized();
    rig.jaw.cut_normal = vec(jaw.at("cut_normal"));
    rig.jaw.vertices = jaw.at("vertices").get<std::vector<int>>();
    rig.jaw.weights = jaw.at("weights").get<std::vector<double>>();
    check_indices(rig.jaw.vertices, rig.jaw.weights.size(), n, "jaw");
    rig.eyelids.left = eyelid_from(j.at("eyelids").at("L"));
    rig.eyelids.right = eyelid_from(j.at("eyelids").at("R"));
    for (const Eyelid* e : {&rig.eyelids.left, &rig.eyelids.right}) {
      check_indices(e->vertices, e->turn.size(), n, "eyelids");
      check_indices(e->vertices, e->stretch.size(), n, "eyelids");
      check_indices(e->vertices, e->slide.size(), n, "eyelids");
      if (!e->widen_turn.empty()) check_indices(e->vertices, e->widen_turn.size(), n, "eyelids");
      if (e->path_knots < 1) throw InputError("rig file: eyelid paths need at least one knot");
      const size_t knots = static_cast<size_t>(e->path_knots);
      check_indices(e->path_vertices, e->path_offsets.size() / knots, n, "eyelid paths");
      if (e->path_offsets.size() % knots) throw InputError("rig file: eyelid paths have a value count unlike their vertex count");
      check_indices(e->hold_vertices, e->hold.size(), n, "eyelid holds");
      check_indices(e->upper_rim, e->upper_rim.size(), n, "eyelid rim");
      check_indices(e->lower_rim, e->lower_rim.size(), n, "eyelid rim");
    }
    rig.followers.vertices = j.at("followers").at("vertices").get<std::vector<int>>();
    rig.followers.anchors = j.at("followers").at("anchors").get<std::vector<int>>();
    check_indices(rig.followers.vertices, rig.followers.anchors.size(), n, "followers");
    check_indices(rig.followers.anchors, rig.followers.anchors.size(), n, "followers");
    rig.notes = j.value("notes", std::vector<std::string>{});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("rig file is incomplete: ") + e.what());
  }
  const Topology topo = build_topology(mesh, default_weld_tolerance(mesh));
  rig.muscles.fields =
      muscle_fields(mesh, topo, skin_of_frame(mesh, topo, rig.frame), rig.muscles.muscles, rig.muscles.together, &rig.jaw,
                    &rig.eyelids);
  return rig;
}

}  // namespace facerig
