#include "facerig/jaw.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "facerig/even_out.hpp"

namespace facerig {
namespace {

Vec3 landmark_or(const Landmarks& l, Landmark k, const Vec3& estimate, const std::string& how,
                 std::vector<std::string>& estimated) {
  if (l[k].found) return l[k].position;
  estimated.push_back(std::string(landmark_name(k)) + ": estimated " + how);
  return estimate;
}

// p turned by `angle` about the jaw's hinge axis. (turn_jaw is evaluate's
// loop: written as AngleAxis * vector in a helper, evaluate ran 10 % slower.)
inline Vec3 turned(const JawRig& jaw, const Vec3& p, double angle) {
  return jaw.hinge_R + Eigen::AngleAxisd(angle, jaw.axis).toRotationMatrix() * (p - jaw.hinge_R);
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// The mandible's lower border: the chin's underside lies about one mouth
// width (corner to corner) below the mouth on ICT's heads, the scan, the
// sample head and the MediaPipe mask alike; in head widths or eye distances
// the mask differs (its width is the face's, its outer eye corners are the
// detector's least sure). The jaw's angles lie a little lower under the
// hinges: 0.05 mouth widths (0.15 let ICT 7100's jaw reach the neck, 0.5 %
// IOD of motion 0.45 W below the mouth; ICT's jawOpen cosine fell by 0.002).
constexpr double kChinDrop = 1.1, kAngleExtra = 0.05;
// In front of the hinges the weight rises over this band (head widths): the
// skin over the ramus stretches; a narrow band folds it when the jaw turns.
constexpr double kBehindBand = 0.08;
// A separate part smaller than this many mouth widths across is a tooth
// (it moves or stays whole); a larger one is gums, tongue, a mouth bag.
constexpr double kSmallPart = 1.0;

}  // namespace

JawRig build_jaw(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin, const Landmarks& l,
                 const HeadFrame& f, const JawOptions& o, double skin_edge) {
  for (Landmark k : {Landmark::mouth_corner_L, Landmark::mouth_corner_R})
    if (!l[k].found) throw InputError(std::string("the jaw needs the mouth corners; ") + landmark_name(k) + " is missing");
  JawRig jaw;
  const double w = f.width;
  const Vec3 corner_l = l[Landmark::mouth_corner_L].position, corner_r = l[Landmark::mouth_corner_R].position;
  const Vec3 mouth = 0.5 * (corner_l + corner_r);
  // A hinge sits below its ear root, or, without ears, at the head's side
  // behind the mouth corners (the jaw's ramus rises about there).
  for (int side : {+1, -1}) {
    const Landmark ear = side > 0 ? Landmark::ear_root_L : Landmark::ear_root_R;
    const Landmark hinge = side > 0 ? Landmark::jaw_hinge_L : Landmark::jaw_hinge_R;
    const Vec3 guess = l[ear].found ? Vec3(l[ear].position - 0.12 * w * f.up)
                                    : f.world(Vec3(side * 0.42 * w, f.local(mouth).y() + 0.12 * w, -0.5 * w));
    const Vec3 h = landmark_or(l, hinge, guess, l[ear].found ? "below the ear root" : "from the head's proportions",
                               jaw.estimated);
    (side > 0 ? jaw.hinge_L : jaw.hinge_R) = h;
  }
  jaw.axis = (jaw.hinge_L - jaw.hinge_R).normalized();
  // The slit's middle: between the lip centres, else the corners' middle.
  const Vec3 slit = l[Landmark::lip_upper_center].found && l[Landmark::lip_lower_center].found
                        ? Vec3(0.5 * (l[Landmark::lip_upper_center].position + l[Landmark::lip_lower_center].position))
                        : mouth;
  const Vec3 chin_lip = l[Landmark::lip_lower_center].found ? l[Landmark::lip_lower_center].position
                                                            : Vec3(mouth - 0.04 * w * f.up);
  Vec3 n = jaw.axis.cross(slit - jaw.hinge_R).normalized();
  if (n.dot(f.up) < 0) n = -n;  // away from the jaw: upwards
  jaw.cut_normal = n;
  const Vec3 on_cut = jaw.hinge_R;
  const double band =
      std::max(o.blend_band * w, skin_edge >= 0 ? skin_edge : median_edge_length(mesh, topo, skin));
  // Only what lies in front of the hinges is jaw; the neck behind them is not.
  Vec3 ahead_dir = f.front - f.front.dot(jaw.axis) * jaw.axis;
  ahead_dir.normalize();
  // Nor is the throat below the mandible: its lower border runs from the
  // chin's underside back to the jaw's angles; the skin under it stretches
  // (neck_fade).
  const double mouth_width = (corner_l - corner_r).norm();
  const Vec3 chin_floor = mouth - kChinDrop * mouth_width * f.up;
  const Vec3 angle_floor = 0.5 * (jaw.hinge_L + jaw.hinge_R) - (kChinDrop + kAngleExtra) * mouth_width * f.up;
  Vec3 floor_normal = jaw.axis.cross(chin_floor - angle_floor).normalized();
  if (floor_normal.dot(f.up) < 0) floor_normal = -floor_normal;
  // The fade widens and sinks from the angles (t = 0) to the chin (t = 1).
  const Vec3 angle_to_chin = chin_floor - angle_floor;
  auto neck_fade = [&](const Vec3& p) {
    const double t = smoothstep((p - angle_floor).dot(angle_to_chin) / angle_to_chin.squaredNorm());
    const double fade_band = w * (o.neck_band + t * (o.throat_band - o.neck_band));
    return smoothstep(0.5 + ((p - chin_floor).dot(floor_normal) + t * o.throat_drop * w) / fade_band);
  };
  const Vec3 mid_hinge = 0.5 * (jaw.hinge_L + jaw.hinge_R);
  // Separate parts: a small one (a tooth) moves whole, with the jaw when
  // its centre lies under the cut (upper incisors reach below the lip line,
  // their centres do not); a large one (ICT's gums and tongue are one piece)
  // is cut like the skin: its lower gums and tongue turn, its upper gums
  // stay. A large part reaching outside the skin (a body, clothes, a ground
  // plane that came with the head) is not in the mouth and stays still.
  std::vector<Eigen::AlignedBox3d> box(static_cast<size_t>(topo.part_count));
  std::vector<Vec3> centre(static_cast<size_t>(topo.part_count), Vec3::Zero());
  std::vector<int> count(static_cast<size_t>(topo.part_count), 0);
  Eigen::AlignedBox3d skin_box;
  for (int v = 0; v < topo.vertex_count(); ++v) {
    const Vec3 p = mesh.vertices.row(v).transpose();
    if (skin[v]) {
      skin_box.extend(p);
      continue;
    }
    box[topo.part[v]].extend(p);
    centre[topo.part[v]] += p;
    ++count[topo.part[v]];
  }
  std::vector<double> part_weight(static_cast<size_t>(topo.part_count), -1);  // -1: cut vertex by vertex
  for (int k = 0; k < topo.part_count; ++k) {
    if (!count[k]) continue;
    if (box[k].diagonal().norm() < kSmallPart * mouth_width)
      part_weight[k] = (centre[k] / count[k] - on_cut).dot(n) < 0 ? 1.0 : 0.0;
    else if (!skin_box.contains(box[k]))
      part_weight[k] = 0.0;
  }
  for (int v = 0; v < topo.vertex_count(); ++v) {
    const Vec3 p = mesh.vertices.row(v).transpose();
    const double below = -(p - on_cut).dot(n);  // > 0 on the jaw's side
    double weight = 0;
    if (!skin[v]) {
      weight = part_weight[topo.part[v]] >= 0 ? part_weight[topo.part[v]] : smoothstep(below / band);
    } else if (below > 0) {
      // The paper's ratio from the nearer hinge, blended across the midline
      // (over a mouth width): with the hinges found a little asymmetric the
      // two ratios differ there, and the switch made a seam under the lower
      // lip (ICT 7104: weights 0.90 and 0.97 an edge apart, 2 triangles
      // turned over in mouth open).
      auto ratio = [&](const Vec3& m) { return std::clamp((p - m).norm() / (chin_lip - m).norm(), 0.0, 1.0); };
      const double to_left = smoothstep(0.5 + (p - mid_hinge).dot(jaw.axis) / mouth_width);
      weight = ((1 - to_left) * ratio(jaw.hinge_R) + to_left * ratio(jaw.hinge_L)) * smoothstep(below / band) *
               smoothstep((p - on_cut).dot(ahead_dir) / (kBehindBand * w)) *
               neck_fade(p);
    }
    if (weight > 0) {
      jaw.vertices.push_back(v);
      jaw.weights.push_back(weight);
    }
  }
  even_out_jaw_folds(jaw, mesh, topo, o.unfold_angle, o.unfold_steps, o.unfold_rounds);
  return jaw;
}

int even_out_jaw_folds(JawRig& jaw, const Mesh& mesh, const Topology& topo, double most_angle, int steps,
                        int rounds) {
  const int n = topo.vertex_count();
  std::vector<double> weight(static_cast<size_t>(n), 0.0);  // by representative
  for (size_t i = 0; i < jaw.vertices.size(); ++i) weight[topo.representative[jaw.vertices[i]]] = jaw.weights[i];
  std::vector<Eigen::Index> reached;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (weight[topo.representative[mesh.triangles(t, k)]] > 0) {
        reached.push_back(t);
        break;
      }
  const size_t n_steps = static_cast<size_t>(std::max(steps, 0));
  std::vector<Points> at(n_steps, mesh.vertices);
  // Each vertex is turned again, and its triangles tested again, only when
  // its weight changed: a round evens out a few rings round the folds, and
  // turning and testing everything at every step, every round, put 25 ms on
  // a noisy ICT head's rig. The steps' turns follow from the first's by the
  // angle-sum rule (Rodrigues' formula): one sine and cosine a vertex. The
  // reached triangles' corners (and their welded copies) are turned first;
  // every other vertex stays at rest until its weight changes.
  std::vector<double> turned_at(static_cast<size_t>(n), 0.0);
  for (Eigen::Index t : reached)
    for (int k = 0; k < 3; ++k) turned_at[static_cast<size_t>(topo.representative[mesh.triangles(t, k)])] = std::nan("");
  for (int v = 0; v < n; ++v)
    if (std::isnan(turned_at[static_cast<size_t>(topo.representative[v])])) turned_at[static_cast<size_t>(v)] = std::nan("");
  auto turn = [&](int v, double w) {
    const Vec3 u = mesh.vertices.row(v).transpose() - jaw.hinge_R;
    const Vec3 across = jaw.axis.cross(u), along = jaw.axis * jaw.axis.dot(u);
    const double step = w * most_angle / static_cast<double>(n_steps);
    const double c1 = std::cos(step), s1 = std::sin(step);
    double c = c1, s = s1;
    for (size_t k = 0; k < n_steps; ++k) {
      at[k].row(v) = (jaw.hinge_R + u * c + across * s + along * (1 - c)).transpose();
      const double next_c = c * c1 - s * s1;
      s = s * c1 + c * s1;
      c = next_c;
    }
  };
  std::vector<int> reached_index(static_cast<size_t>(mesh.triangles.rows()), -1);
  std::vector<Vec3> rest_normal;
  std::vector<char> stale, folds;
  auto reach = [&](Eigen::Index t) {
    reached_index[static_cast<size_t>(t)] = static_cast<int>(rest_normal.size());
    rest_normal.push_back(triangle_normal(mesh.vertices, mesh.triangles.row(t).transpose()));
    stale.push_back(1);
    folds.push_back(0);
  };
  for (Eigen::Index t : reached) reach(t);
  auto folded = [&](const std::vector<double>& w) {
    for (int v = 0; v < n; ++v) {
      const int r = topo.representative[v];
      if (w[r] == turned_at[static_cast<size_t>(v)]) continue;
      turned_at[static_cast<size_t>(v)] = w[r];
      turn(v, w[r]);
      // (a vertex evened out from 0 moves triangles that nothing moved
      // before: those are tested from now on. Left out, ICT 7000 with
      // noise opened its mouth over one it had turned over so.)
      for (int k = topo.face_offsets[r]; k < topo.face_offsets[r + 1]; ++k) {
        const int t = topo.faces[k];
        if (reached_index[static_cast<size_t>(t)] < 0) reached.push_back(t), reach(t);
        stale[static_cast<size_t>(reached_index[static_cast<size_t>(t)])] = 1;
      }
    }
    std::vector<Eigen::Index> out;
    for (size_t i = 0; i < reached.size(); ++i) {
      if (stale[i]) {
        const Vec3& before = rest_normal[i];
        folds[i] = before.squaredNorm() > 0 && std::any_of(at.begin(), at.end(), [&](const Points& x) {
                     return before.dot(triangle_normal(x, mesh.triangles.row(reached[i]).transpose())) <= 0;
                   });
        stale[i] = 0;
      }
      if (folds[i]) out.push_back(reached[i]);
    }
    return out;
  };
  const std::vector<double> first = weight;
  const auto [best, fewest] = even_out_folds(
      weight, mesh, topo, [](int) { return false; }, [](int) { return false; }, folded, rounds);
  if (best == first) return static_cast<int>(fewest);
  // (only the evened-out vertices change: a copy welded to skin from
  // another part may have had its own weight)
  std::vector<double> own(static_cast<size_t>(n), 0.0);
  for (size_t i = 0; i < jaw.vertices.size(); ++i) own[jaw.vertices[i]] = jaw.weights[i];
  jaw.vertices.clear();
  jaw.weights.clear();
  for (int v = 0; v < n; ++v) {
    const int r = topo.representative[v];
    const double w = best[r] != first[r] ? best[r] : own[v];
    if (w > 0) {
      jaw.vertices.push_back(v);
      jaw.weights.push_back(w);
    }
  }
  return static_cast<int>(fewest);
}

JawTurn::JawTurn(const JawRig& jaw, int vertex_count, double angle)
    : hinge_(jaw.hinge_R), slot_(static_cast<size_t>(vertex_count), -1) {
  for (size_t i = 0; i < jaw.vertices.size(); ++i) {
    slot_[static_cast<size_t>(jaw.vertices[i])] = static_cast<int>(turn_.size());
    turn_.push_back(Eigen::AngleAxisd(jaw.weights[i] * angle, jaw.axis).toRotationMatrix());
  }
}

void turn_jaw(Points& x, const JawRig& jaw, double angle) {
  if (angle == 0) return;
  // Opening turns the chin down: about the axis R -> L, a positive turn
  // takes the front (up x axis) downwards.
  for (size_t i = 0; i < jaw.vertices.size(); ++i) {
    const int v = jaw.vertices[i];
    x.row(v) = turned(jaw, x.row(v).transpose(), jaw.weights[i] * angle).transpose();
  }
}

Points pose_jaw(const Points& rest, const JawRig& jaw, double angle) {
  Points out = rest;
  turn_jaw(out, jaw, angle);
  return out;
}

}  // namespace facerig
