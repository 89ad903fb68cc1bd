#include "facerig/muscle_rig.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <unordered_map>
#include <utility>

#include "facerig/unfold_field.hpp"

namespace facerig {

namespace {

// Rounds of unfold_field: the folds a field makes on its own went within
// 1-5 rounds on the 16 heads checked (sample head, scan, MediaPipe, ICT
// neutral and 7000-7011); the cap bounds a pathological mesh.
constexpr int kUnfoldRounds = 30;
// Passes over the pairs that contract together (unfold_pairs).
constexpr int kPairPasses = 4;

// The skin vertex nearest p.
Vec3 on_skin(const Mesh& mesh, const std::vector<char>& skin, const Vec3& p) {
  double best = 1e300;
  Vec3 at = p;
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    if (!skin[v]) continue;
    const double d2 = (mesh.vertices.row(v).transpose() - p).squaredNorm();
    if (d2 < best) { best = d2; at = mesh.vertices.row(v).transpose(); }
  }
  return at;
}

// Each right muscle (`<name>_R`) as the mirror image of its left partner:
// mirror-averaged landmarks put both ends in mirror places, but the skin
// vertex nearest a point between vertices may lie on the other side of it on
// the right than on the left, and a narrow cone then reaches other skin
// (ICT's neutral: 1.9 % IOD of asymmetry in disgust, from the nose wings).
void mirror_right_from_left(std::vector<LinearMuscle>& muscles, const ExactMirror& m) {
  for (LinearMuscle& right : muscles) {
    if (right.name.size() < 2 || right.name.compare(right.name.size() - 2, 2, "_R") != 0) continue;
    const std::string left_name = right.name.substr(0, right.name.size() - 2) + "_L";
    for (const LinearMuscle& left : muscles)
      if (left.name == left_name) {
        right.origin = reflect(left.origin, m);
        right.insertion = reflect(left.insertion, m);
        right.falloff_start = left.falloff_start;
        right.falloff_end = left.falloff_end;
        right.bound_point = reflect(left.bound_point, m);
        right.bound_normal = reflect(left.bound_point + left.bound_normal, m) - right.bound_point;
        right.bound_across = reflect(left.bound_point + left.bound_across, m) - right.bound_point;
      }
  }
}

// Muscles that lie side by side and pull the same way, so that they fold
// the skin between them when they contract together although neither
// does alone: the levator labii superioris and its alaeque nasi part
// (ICT 7006's disgust: 4 triangles beside the nose wing turned over), the
// zygomatic major and the risorius (the MediaPipe mask's "ee": 2 at the
// rim by the jaw, with the jaw a little open). Each
// such pair, on each side, is unfolded as one (unfold_fields). Only these,
// named: unfolding every pair that overlaps, or every pair whose
// displacements agree (a cosine over 0.5 or 0.7 where both reach), also
// eased pairs whose sum at full strength no expression asks for, and
// smiles failed on up to 11 of the 20 ICT heads checked (ICT 7106's corners
// rose 0.3-0.5 % IOD instead of 8-9).
// The zygomatic major is held as it is (unfold_fields' `held`) and only the
// risorius eased: easing both dug into the zygomatic's field at the mouth
// corner (ICT 7301, 7305 and 7306: one corner rose 1.6-2.6 % IOD in a smile,
// the other 7-8). The levators are eased both: holding either one left
// disgust folds on 3 of 36 ICT heads.
struct SideBySide {
  const char* first;
  const char* second;
  size_t held;  // how many of the two, from the first, stay as they are
};
constexpr SideBySide kSideBySide[] = {
    {"levator_labii_superioris", "levator_labii_alaeque_nasi", 0},
    {"zygomatic_major", "risorius", 1},
};

// Muscles that contract together (kSideBySide, and each muscle with its
// mirror partner where their fields meet), unfolded pair by pair, pass after
// pass until a pass eases nothing (at most kPairPasses): easing one pair
// changes a field another pair shares.
// Mirror partners meet at the midline (on the scan and ICT heads: the
// levators, the frontalis, the zygomatics' cones across the lips, the
// chin's muscles), every symmetric expression contracts the two
// together, and neither one's own unfolding sees what their sum does there:
// ICT 7709's disgust turned a triangle under the nose over, the two levators
// pulling it up from both sides. Eased both, as the levators are. One pass
// of each kind did not do: the mirror pass eased ICT 7810's left levator
// and its pair with the alaeque nasi then folded a triangle by the nose wing,
// and in the other order the side pass folded 7709's again.
void unfold_pairs(std::vector<MuscleField>& fields, const Mesh& mesh, const Topology& topo) {
  auto named = [&](const std::string& name) -> MuscleField* {
    for (MuscleField& f : fields)
      if (f.name == name) return &f;
    return nullptr;
  };
  struct Pair {
    MuscleField *a, *b;
    size_t held;
  };
  std::vector<Pair> pairs;
  for (const SideBySide& pair : kSideBySide)
    for (const char* side : {"_L", "_R"}) {
      MuscleField* fa = named(std::string(pair.first) + side);
      MuscleField* fb = named(std::string(pair.second) + side);
      if (fa && fb) pairs.push_back({fa, fb, pair.held});
    }
  for (MuscleField& left : fields) {
    if (left.name.size() < 2 || left.name.compare(left.name.size() - 2, 2, "_L") != 0) continue;
    MuscleField* right = named(left.name.substr(0, left.name.size() - 2) + "_R");
    if (!right) continue;
    std::vector<int> a = left.vertices, b = right->vertices, shared;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
    if (!shared.empty()) pairs.push_back({&left, right, 0});
  }
  // A pair runs again only when another pair has eased one of its fields
  // since it last ran (each field's version counts its easings).
  std::unordered_map<const MuscleField*, int> version;
  std::vector<std::pair<int, int>> ran(pairs.size(), {-1, -1});
  for (int pass = 0; pass < kPairPasses; ++pass) {
    bool eased = false;
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Pair& p = pairs[i];
      if (ran[i] == std::make_pair(version[p.a], version[p.b])) continue;
      const std::vector<Vec3> a = p.a->displacement, b = p.b->displacement;
      unfold_fields({p.a, p.b}, mesh, topo, kUnfoldRounds, p.held);
      if (p.a->displacement != a) ++version[p.a], eased = true;
      if (p.b->displacement != b) ++version[p.b], eased = true;
      ran[i] = {version[p.a], version[p.b]};
    }
    if (!eased) break;
  }
}

}  // namespace

MuscleRig build_muscle_rig(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                           const Landmarks& landmarks, const HeadFrame& frame, const ExactMirror* mirror) {
  MuscleRig rig;
  rig.muscles = place_face_muscles(landmarks, frame);
  // The muscle's ends onto the skin: placed from landmarks alone they float
  // a little in front of or behind it, and a cone whose axis runs under the
  // skin reaches it only near its ends. On the surface the cone's axis
  // follows the skin (a chord of it), as Waters' vectors do.
  // A midline muscle's ends stay on the midline (the nearest skin vertex may
  // lie to one side of it, and the muscle would pull the face askew).
  auto snap = [&](const Vec3& p) {
    Vec3 q = on_skin(mesh, skin, p);
    if (std::abs(frame.local(p).x()) <= 1e-9 * frame.width) q -= frame.left.dot(q - frame.nose) * frame.left;
    return q;
  };
  // On a mesh whose triangles are larger than a muscle is long both ends can
  // snap to one vertex (and a muscle with no length has no field): a muscle
  // that snapping would shorten below a fifth of its length keeps the ends the
  // landmarks gave it.
  for (LinearMuscle& m : rig.muscles.linear) {
    const double length = (m.insertion - m.origin).norm();
    const Vec3 origin = snap(m.origin), insertion = snap(m.insertion);
    const double scale = (insertion - origin).norm() / length;
    if (!(scale >= 0.2)) continue;
    m.origin = origin;
    m.insertion = insertion;
    m.falloff_start *= scale;
    m.falloff_end *= scale;
  }
  if (mirror) mirror_right_from_left(rig.muscles.linear, *mirror);
  rig.fields = muscle_fields(mesh, topo, skin, rig.muscles);
  return rig;
}

std::vector<MuscleField> muscle_fields(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                                       const FaceMuscles& muscles) {
  std::vector<MuscleField> fields;
  for (const LinearMuscle& m : muscles.linear) fields.push_back(linear_field(m, mesh.vertices, &skin));
  for (const SphincterMuscle& m : muscles.sphincters) fields.push_back(sphincter_field(m, mesh.vertices, &skin));
  for (MuscleField& f : fields) unfold_field(f, mesh, topo, kUnfoldRounds);
  unfold_pairs(fields, mesh, topo);
  return fields;
}

}  // namespace facerig
