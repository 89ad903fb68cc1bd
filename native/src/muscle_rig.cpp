#include "facerig/muscle_rig.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <string>
#include <unordered_map>
#include <utility>

#include "facerig/normals_at_scale.hpp"
#include "facerig/spatial_grid.hpp"
#include "facerig/unfold_field.hpp"

namespace facerig {

namespace {

// Rounds of unfold_field: the folds a field makes on its own went within
// 1-5 rounds on the 16 heads checked (sample head, scan, MediaPipe, ICT
// neutral and 7000-7011); the cap bounds a pathological mesh.
constexpr int kUnfoldRounds = 30;
// Passes over the muscles that contract together (unfold_together).
constexpr int kPairPasses = 4;
// A muscle that pulls along the skin (LinearMuscle::along_skin) takes the
// skin's normal at this share of its length, or of its fall-off's start
// where that lies beyond its insertion (its pull is strongest there: the
// depressor supercilii's, 1.6 times its length; at its length its lattice
// was 4 times as fine, and the scan's rig build 29 % over session 21's
// code instead of 15 %, in paired runs): the skull's curve, not the skin's. With normals
// averaged evenly within 0.1 of the length, they turned with the eye
// socket's curve and the upper lid's crease, the frontalis bellies bent
// their pulls apart there, and surprise folded 1-5 triangles by the inner
// eye corner or on the brow on 17 of the 192 heads checked (the scan, ICT);
// within 0.25 on 2 of those 17, within 0.5 on none, for the same brow raise
// (browInnerUp's cosine 0.759 / 0.760 / 0.755 on ICT 7000-7011).
constexpr double kAlongSkinScale = 0.5;

// Muscles that pull along the skin, in order of scale (kAlongSkinScale's
// length or fall-off start), share one lattice of normals until the next's
// scale is this many times the one before's: each lattice is at the scale
// of its group's first. On the scan the frontalis bellies (0.21-0.34 of the
// width) and the depressor supercilii (0.23) share one. A depressor of
// 0.09 once had its own: at its scale for all, the frontalis' lattice was
// 14 times as fine and the scan's rig took 13 ms instead of 8. Grouped by
// length, the depressor (0.14-0.17 long, fall-off start 0.23-0.27) lay
// right at the gap from the secondary frontalis (0.17-0.21), on one side of
// it or the other by the head.
constexpr double kScaleGap = 1.5;

// The skin's normals for the muscles that pull along it, in groups of
// similar scale (kScaleGap), each at the scale of its smallest
// (kAlongSkinScale: its length or fall-off start) over the skin within
// that scale of where its muscles reach (the frontalis: a quarter of the
// scan's skin).
struct SlidingNormals {
  std::vector<std::unique_ptr<NormalsAtScale>> lattices;
  std::vector<int> of;  // by muscle: its lattice, -1 for a muscle that pulls straight
  SkinNormal operator[](size_t muscle) const {
    if (of[muscle] < 0) return nullptr;
    return [&n = *lattices[static_cast<size_t>(of[muscle])]](int v) { return n(v); };
  }
};

SlidingNormals sliding_normals(const Mesh& mesh, const std::vector<char>& skin, const Topology& topo,
                               const std::vector<LinearMuscle>& muscles, const VertexRuns& runs) {
  SlidingNormals out;
  out.of.assign(muscles.size(), -1);
  auto scale = [&](size_t i) {
    return std::max((muscles[i].insertion - muscles[i].origin).norm(), muscles[i].falloff_start);
  };
  std::vector<size_t> sliding;
  for (size_t i = 0; i < muscles.size(); ++i)
    if (muscles[i].along_skin > 0) sliding.push_back(i);
  std::stable_sort(sliding.begin(), sliding.end(), [&](size_t a, size_t b) { return scale(a) < scale(b); });
  for (size_t first = 0; first < sliding.size();) {
    const double radius = kAlongSkinScale * scale(sliding[first]);
    size_t last = first;
    std::vector<char> around(skin.size(), 0);
    for (; last < sliding.size() && (last == first || scale(sliding[last]) <= kScaleGap * scale(sliding[last - 1]));
         ++last) {
      const LinearMuscle& m = muscles[sliding[last]];
      const double reach = (m.falloff_end + radius) * (m.falloff_end + radius);
      for_each_unskipped(mesh.vertices, &runs, m.origin, reach, [&](Eigen::Index v) {
        around[v] |= skin[v] && (mesh.vertices.row(v).transpose() - m.origin).squaredNorm() < reach;
      });
      out.of[sliding[last]] = static_cast<int>(out.lattices.size());
    }
    out.lattices.push_back(std::make_unique<NormalsAtScale>(mesh, topo, around, radius));
    first = last;
  }
  return out;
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

// Muscles that contract together, unfolded as one (unfold_fields): the
// first `held` stay as they are.
struct Together {
  std::vector<MuscleField*> fields;
  std::vector<double> contractions;
  size_t held = 0;
  double jaw = 0;  // radians: the expression opens the jaw too
  double blink_L = 0, blink_R = 0;  // and blinks (the lids turn the skin after the muscles)
  // Known to fold nothing as the fields are: runs only once another set has
  // eased one of them.
  bool clean = false;
};

MuscleField* named(std::vector<MuscleField>& fields, const std::string& name) {
  for (MuscleField& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

// kSideBySide's pairs, and each muscle with its mirror partner where their
// fields meet. Mirror partners meet at the midline (on the scan and ICT
// heads: the levators, the frontalis, the zygomatics' cones across the lips,
// the chin's muscles), every symmetric expression contracts the two
// together, and neither one's own unfolding sees what their sum does there:
// ICT 7709's disgust turned a triangle under the nose over, the two levators
// pulling it up from both sides. Eased both, as the levators are.
std::vector<Together> pairs_together(std::vector<MuscleField>& fields) {
  std::vector<Together> pairs;
  for (const SideBySide& pair : kSideBySide)
    for (const char* side : {"_L", "_R"}) {
      MuscleField* fa = named(fields, std::string(pair.first) + side);
      MuscleField* fb = named(fields, std::string(pair.second) + side);
      if (fa && fb) pairs.push_back({{fa, fb}, {1.0, 1.0}, pair.held});
    }
  for (MuscleField& left : fields) {
    if (left.name.size() < 2 || left.name.compare(left.name.size() - 2, 2, "_L") != 0) continue;
    MuscleField* right = named(fields, left.name.substr(0, left.name.size() - 2) + "_R");
    if (!right) continue;
    std::vector<int> a = left.vertices, b = right->vertices, shared;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
    if (!shared.empty()) pairs.push_back({{&left, right}, {1.0, 1.0}, 0});
  }
  return pairs;
}

// Each expression's muscles (MuscleRig::together), the ones it contracts
// most held: the expression's own mover stays, its helpers give way where
// their sum folds the skin. With the jaw's angle, where the expression
// opens it (a single muscle too): the jaw turns the muscles' skin after
// them, and a triangle that neither folds alone can fold so (ICT 7514's
// viseme U: orbicularis oris with the jaw at 4 degrees). On ICT 7000-7011 decimated to a third and to a
// seventh of their faces (large triangles across the cheeks) the zygomatic
// major with the zygomatic minor folded 1-2 cheek triangles in a smile on 6
// of the 24, though neither does alone (and fear or disgust 1 on 3 more);
// easing the major as well (the pair as one of kSideBySide) left a mouth
// corner rising 2.9 % IOD instead of 3.1.
std::vector<Together> expressions_together(std::vector<MuscleField>& fields, const std::vector<Preset>& together) {
  std::vector<Together> sets;
  for (const Preset& p : together) {
    std::vector<std::pair<double, MuscleField*>> used;
    for (const auto& [name, value] : p.controls)
      if (MuscleField* f = named(fields, name)) used.emplace_back(value, f);
    std::stable_sort(used.begin(), used.end(),
                     [](const auto& a, const auto& b) { return std::abs(a.first) > std::abs(b.first); });
    Together t;
    for (const auto& [name, value] : p.controls) {
      if (name == kJawControl) t.jaw += jaw_radians(value);
      if (name == kBlinkLeftControl) t.blink_L += value;
      if (name == kBlinkRightControl) t.blink_R += value;
    }
    for (const auto& [value, f] : used) {
      t.fields.push_back(f);
      t.contractions.push_back(value);
      if (std::abs(value) == std::abs(used.front().first)) ++t.held;
    }
    if (t.held == used.size()) t.held = 0;  // (no helpers: all of them give way alike)
    const bool after = t.jaw != 0 || t.blink_L != 0 || t.blink_R != 0;
    if (t.fields.size() >= 2 || (after && !t.fields.empty())) sets.push_back(std::move(t));
  }
  return sets;
}

// Where evaluate takes a vertex after the muscles have moved it to p: the
// lids' blinks (as blink_over: a lid vertex goes where the blink takes it at
// rest, plus the muscles' pull; held skin keeps 1 - blink * hold of the
// pull), then the jaw's turn.
class AfterMuscles {
 public:
  AfterMuscles(const Mesh& mesh, const JawRig* jaw, double angle, const EyelidRig* lids, double blink_L,
               double blink_R)
      : rest_(mesh.vertices) {
    if (lids && (blink_L != 0 || blink_R != 0)) {
      blinked_ = mesh.vertices;
      keep_.assign(static_cast<size_t>(mesh.vertices.rows()), 1.0);
      for (const auto& [lid, amount] : {std::pair{&lids->left, blink_L}, std::pair{&lids->right, blink_R}}) {
        blink_over(blinked_, mesh.vertices, *lid, amount);
        for (size_t i = 0; i < lid->hold_vertices.size(); ++i)
          keep_[static_cast<size_t>(lid->hold_vertices[i])] *= pull_kept(*lid, i, amount);
      }
    }
    if (jaw && angle != 0) turn_.emplace(*jaw, static_cast<int>(mesh.vertices.rows()), angle);
  }
  Vec3 operator()(int v, const Vec3& p) const {
    const Vec3 q = keep_.empty() ? p
                                 : Vec3(blinked_.row(v).transpose() +
                                        keep_[static_cast<size_t>(v)] * (p - rest_.row(v).transpose()));
    return turn_ ? (*turn_)(v, q) : q;
  }

 private:
  const Points& rest_;
  Points blinked_;            // the rest blinked (none without blinks)
  std::vector<double> keep_;  // by vertex: the share of the pull the blinks keep
  std::optional<JawTurn> turn_;
};

// Whether muscles contracted together turn any triangle they reach over:
// the quick test before unfold_fields, which sets up for mending and costs
// several times as much (most sets fold nothing; testing every expression
// in unfold_fields alone put 1.4 ms on the scan's rig). Each field's
// triangles are listed once: easing changes a field's displacements, never
// the vertices it reaches.
class FoldTest {
 public:
  FoldTest(const Mesh& mesh, const Topology& topo, const std::vector<MuscleField>& fields, const JawRig* jaw,
           const EyelidRig* lids)
      : mesh_(mesh), x_(mesh.vertices), seen_(static_cast<size_t>(mesh.triangles.rows()), 0),
        rest_normal_(static_cast<size_t>(mesh.triangles.rows())), jaw_(jaw), lids_(lids) {
    for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) rest_normal_[static_cast<size_t>(t)] = normal(mesh.vertices, t);
    for (const MuscleField& f : fields) {
      std::vector<int>& list = triangles_[&f];
      ++stamp_;
      for (int v : f.vertices) {
        const int r = topo.representative[v];
        for (int k = topo.face_offsets[r]; k < topo.face_offsets[r + 1]; ++k)
          if (seen_[topo.faces[k]] != stamp_) {
            seen_[topo.faces[k]] = stamp_;
            list.push_back(topo.faces[k]);
          }
      }
    }
  }

  bool folds(const Together& t) {
    for (size_t m = 0; m < t.fields.size(); ++m) {
      const MuscleField& f = *t.fields[m];
      for (size_t i = 0; i < f.vertices.size(); ++i)
        x_.row(f.vertices[i]) += t.contractions[m] * f.displacement[i].transpose();
    }
    // (as turned_over, with the rest normals worked out once; with the lids
    // or the jaw after them, what those turn over on their own is not the
    // muscles')
    const Afterwards* then = has_after(t) ? &afterwards(t) : nullptr;
    auto turns_over = [&](int tri) {
      const Vec3& before = rest_normal_[static_cast<size_t>(tri)];
      if (!(before.squaredNorm() > 0)) return false;
      if (!then) return before.dot(normal(x_, tri)) <= 0;
      return !then->folds_alone(tri) && before.dot(after_normal(x_, tri, then->after)) <= 0;
    };
    // Each triangle a field reaches once, in the fields' order, until one turns over.
    ++stamp_;
    bool any = false;
    for (size_t m = 0; m < t.fields.size() && !any; ++m)
      for (int tri : triangles_.at(t.fields[m])) {
        if (seen_[tri] == stamp_) continue;
        seen_[tri] = stamp_;
        if ((any = turns_over(tri))) break;
      }
    for (const MuscleField* f : t.fields)
      for (int v : f->vertices) x_.row(v) = mesh_.vertices.row(v);
    return any;
  }

  // Whether the lids or the jaw move the set's skin after its muscles.
  bool has_after(const Together& t) const {
    return (jaw_ && t.jaw != 0) || (lids_ && (t.blink_L != 0 || t.blink_R != 0));
  }
  // What they do then, worked out once a jaw angle and blinks.
  const AfterMuscles& after(const Together& t) { return afterwards(t).after; }

 private:
  Vec3 normal(const Points& x, Eigen::Index t) const { return triangle_normal(x, mesh_.triangles.row(t).transpose()); }
  // The normal with `after` applied to x.
  Vec3 after_normal(const Points& x, Eigen::Index t, const AfterMuscles& after) const {
    Vec3 c[3];
    for (int k = 0; k < 3; ++k) {
      const int v = mesh_.triangles(t, k);
      c[k] = after(v, x.row(v).transpose());
    }
    return (c[1] - c[0]).cross(c[2] - c[0]);
  }

  // What comes after the muscles for one jaw angle and blinks, and what that
  // alone turns over (worked out once a triangle: the expressions share a
  // few angles and blinks).
  struct Afterwards {
    const FoldTest& test;
    AfterMuscles after;
    mutable std::vector<signed char> alone;  // by triangle: -1 not yet known
    bool folds_alone(int t) const {
      signed char& a = alone[static_cast<size_t>(t)];
      if (a < 0) a = test.rest_normal_[static_cast<size_t>(t)].dot(test.after_normal(test.mesh_.vertices, t, after)) <= 0;
      return a != 0;
    }
  };
  const Afterwards& afterwards(const Together& t) {
    const double jaw = jaw_ ? t.jaw : 0, left = lids_ ? t.blink_L : 0, right = lids_ ? t.blink_R : 0;
    const auto key = std::make_tuple(jaw, left, right);
    auto found = afterwards_.find(key);
    if (found != afterwards_.end()) return found->second;
    Afterwards a{*this, AfterMuscles(mesh_, jaw_, jaw, lids_, left, right),
                 std::vector<signed char>(static_cast<size_t>(mesh_.triangles.rows()), -1)};
    return afterwards_.emplace(key, std::move(a)).first->second;
  }

  const Mesh& mesh_;
  Points x_;
  std::vector<unsigned> seen_;
  std::vector<Vec3> rest_normal_;
  std::unordered_map<const MuscleField*, std::vector<int>> triangles_;
  unsigned stamp_ = 0;
  const JawRig* jaw_;
  const EyelidRig* lids_;
  std::map<std::tuple<double, double, double>, Afterwards> afterwards_;
};

// The sets unfolded one by one, pass after pass until a pass eases nothing
// (at most kPairPasses): easing one set changes a field another shares. One
// pass did not do: the mirror pairs eased ICT 7810's left levator and its
// pair with the alaeque nasi then folded a triangle by the nose wing, and in
// the other order the side pairs folded 7709's again.
void unfold_together(const std::vector<Together>& sets, FoldTest& test, const Mesh& mesh, const Topology& topo) {
  // A set runs again only when another has eased one of its fields since
  // it last ran (each field's version counts its easings).
  std::unordered_map<const MuscleField*, int> version;
  auto versions = [&](const Together& t) {
    std::vector<int> out;
    for (const MuscleField* f : t.fields) out.push_back(version[f]);
    return out;
  };
  std::vector<std::vector<int>> ran(sets.size());
  for (size_t i = 0; i < sets.size(); ++i)
    if (sets[i].clean) ran[i] = versions(sets[i]);
  for (int pass = 0; pass < kPairPasses; ++pass) {
    bool eased = false;
    for (size_t i = 0; i < sets.size(); ++i) {
      const Together& t = sets[i];
      if (ran[i] == versions(t)) continue;
      if (test.folds(t)) {
        std::vector<std::vector<Vec3>> before;
        for (const MuscleField* f : t.fields) before.push_back(f->displacement);
        AfterFields then;
        if (test.has_after(t)) then = [&after = test.after(t)](int v, const Vec3& p) { return after(v, p); };
        // Where the muscles it holds fold the skin among themselves, easing
        // the others cannot mend it, so then they all give way (surprise's
        // frontalis inner and major bellies, both at 1: the scan's upper lid
        // by the inner eye corner with a jitter of 0.01 % of its size).
        if (unfold_fields(t.fields, t.contractions, mesh, topo, kUnfoldRounds, t.held, then) > 0 && t.held > 0)
          unfold_fields(t.fields, t.contractions, mesh, topo, kUnfoldRounds, 0, then);
        for (size_t m = 0; m < t.fields.size(); ++m)
          if (t.fields[m]->displacement != before[m]) ++version[t.fields[m]], eased = true;
      }
      ran[i] = versions(t);
    }
    if (!eased) break;
  }
}

// Each expression's controls that name a muscle, by the muscle's own name:
// a name without a side stands for both sides; and its jaw angle and blinks
// (the lids and the jaw move the muscles' skin after them). Names of no
// muscle drop out, and an expression without muscles.
std::vector<Preset> muscles_of(const std::vector<Preset>& expressions, const FaceMuscles& muscles) {
  std::vector<std::string> names;
  for (const LinearMuscle& m : muscles.linear) names.push_back(m.name);
  for (const SphincterMuscle& m : muscles.sphincters) names.push_back(m.name);
  std::vector<Preset> out;
  for (const Preset& e : expressions) {
    Preset p;
    p.name = e.name;
    auto add = [&](const std::string& name, double value) {
      if (std::find(names.begin(), names.end(), name) == names.end() || value == 0) return;
      for (auto& [n, v] : p.controls)
        if (n == name) return void(v += value);
      p.controls.emplace_back(name, value);
    };
    double jaw = 0, blink_L = 0, blink_R = 0;
    for (const auto& [control, value] : e.controls) {
      add(control, value);
      add(control + "_L", value);
      add(control + "_R", value);
      if (control == kJawControl) jaw += value;
      if (control == kBlinkControl || control == kBlinkLeftControl) blink_L += value;
      if (control == kBlinkControl || control == kBlinkRightControl) blink_R += value;
    }
    if (p.controls.empty()) continue;
    if (jaw != 0) p.controls.emplace_back(kJawControl, jaw);
    if (blink_L != 0) p.controls.emplace_back(kBlinkLeftControl, blink_L);
    if (blink_R != 0) p.controls.emplace_back(kBlinkRightControl, blink_R);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

MuscleRig build_muscle_rig(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                           const Landmarks& landmarks, const HeadFrame& frame, const ExactMirror* mirror,
                           const std::vector<Preset>& expressions, const JawRig* jaw, const EyelidRig* lids) {
  MuscleRig rig;
  rig.muscles = place_face_muscles(landmarks, frame);
  // The muscle's ends onto the skin: placed from landmarks alone they float
  // a little in front of or behind it, and a cone whose axis runs under the
  // skin reaches it only near its ends. On the surface the cone's axis
  // follows the skin (a chord of it), as Waters' vectors do.
  // A midline muscle's ends stay on the midline (the nearest skin vertex may
  // lie to one side of it, and the muscle would pull the face askew).
  const SpatialGrid on_skin(positions(mesh, representatives(topo, skin)), 0.01 * frame.width);
  auto snap = [&](const Vec3& p) {
    const int nearest = on_skin.nearest(p);
    Vec3 q = nearest >= 0 ? on_skin.point(nearest) : p;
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
  rig.together = muscles_of(expressions, rig.muscles);
  rig.fields = muscle_fields(mesh, topo, skin, rig.muscles, rig.together, jaw, lids);
  return rig;
}

std::vector<MuscleField> muscle_fields(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                                       const FaceMuscles& muscles, const std::vector<Preset>& together,
                                       const JawRig* jaw, const EyelidRig* lids) {
  std::vector<MuscleField> fields;
  const VertexRuns runs = vertex_runs(mesh.vertices);
  const SlidingNormals normals = sliding_normals(mesh, skin, topo, muscles.linear, runs);
  for (size_t i = 0; i < muscles.linear.size(); ++i)
    fields.push_back(linear_field(muscles.linear[i], mesh.vertices, &skin, normals[i], &runs));
  for (const SphincterMuscle& m : muscles.sphincters) fields.push_back(sphincter_field(m, mesh.vertices, &skin));
  // Each alone first; the quick test passes most as they are.
  FoldTest test(mesh, topo, fields, jaw, lids);
  std::vector<Together> alone;
  for (MuscleField& f : fields) {
    Together t{{&f}, {1.0}, 0};
    t.clean = !test.folds(t) || unfold_field(f, mesh, topo, kUnfoldRounds) == 0;
    alone.push_back(std::move(t));
  }
  std::vector<Together> sets = pairs_together(fields);
  for (Together& t : expressions_together(fields, together)) sets.push_back(std::move(t));
  // (each alone again, once another set has eased it: eased for ICT 7423's
  // mouthStretchRight, its depressor anguli oris folded 10 triangles alone)
  for (Together& t : alone) sets.push_back(std::move(t));
  unfold_together(sets, test, mesh, topo);
  return fields;
}

}  // namespace facerig
