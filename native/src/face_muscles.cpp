// Where each muscle goes. Positions are worked out in the head frame
// (left, up, front from the nose tip) with side = +1 for the subject's left,
// and every offset is a fraction of the head's width W: a muscle's origin
// sits on bone, a little under the skin (behind it, "depth"), its insertion
// in the skin at a landmark. Zone angles are in degrees; `share` is the fall-
// off start as a share of the muscle's length (the paper's c), `reach` the
// fall-off end, `strength` how far the skin near the fall-off start moves at
// full contraction, as a share of the length. The paths come from the
// anatomy atlases' muscle paths scaled to the landmarks, not from a fit; the
// strengths were set so that a contraction of 1 moves about as far as ICT
// FaceKit's artist-made shape for that muscle's action (seeds 7000-7004,
// scripts/compare_ict_expressions.py's best scale), short of folding skin.
#include "facerig/face_muscles.hpp"

#include <cmath>

#include "facerig/estimated_brows.hpp"

namespace facerig {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kBone = 0.03;  // origins lie this far (in W) under the skin
constexpr double kSlitMargin = 0.2;  // see add_side's bound
constexpr double kSlitBand = 0.1;    // likewise
constexpr double kTempleDepth = 0.1;  // see the depressor supercilii's bound

Vec3 lerp(const Vec3& a, const Vec3& b, double t) { return a + t * (b - a); }

// The landmarks in frame-local coordinates, estimated where missing.
class Face {
 public:
  Face(const Landmarks& l, const HeadFrame& f, std::vector<std::string>& estimated)
      : l_(l), f_(f), w_(f.width), estimated_(estimated) {
    for (Landmark k : {Landmark::eye_inner_L, Landmark::eye_inner_R, Landmark::eye_outer_L, Landmark::eye_outer_R,
                       Landmark::mouth_corner_L, Landmark::mouth_corner_R})
      if (!l[k].found)
        throw InputError(std::string("the muscles need the eye and mouth corners; ") + landmark_name(k) +
                         " is missing: " + l[k].reason);
  }
  double w() const { return w_; }
  Vec3 offset(int side, double x, double y, double z) const { return w_ * Vec3(side * x, y, z); }
  Vec3 get(Landmark k) const { return f_.local(l_[k].position); }
  Vec3 eye_inner(int s) const { return get(s > 0 ? Landmark::eye_inner_L : Landmark::eye_inner_R); }
  Vec3 eye_outer(int s) const { return get(s > 0 ? Landmark::eye_outer_L : Landmark::eye_outer_R); }
  Vec3 eye_centre(int s) const { return 0.5 * (eye_inner(s) + eye_outer(s)); }
  Vec3 mouth(int s) const { return get(s > 0 ? Landmark::mouth_corner_L : Landmark::mouth_corner_R); }
  Vec3 mouth_centre() const { return 0.5 * (mouth(1) + mouth(-1)); }
  Vec3 nose_tip() const { return get(Landmark::nose_tip); }
  // Estimates follow the "three courts, five eyes" proportions of the search.
  Vec3 ear_root(int s) const {
    return or_else(s > 0 ? Landmark::ear_root_L : Landmark::ear_root_R, offset(s, 0.47, 0.0, -0.55),
                   "at the side of the head, level with the nose tip");
  }
  Vec3 nose_wing(int s) const {
    return or_else(s > 0 ? Landmark::nose_wing_L : Landmark::nose_wing_R, offset(s, 0.12, -0.03, -0.08),
                   "beside the nose tip");
  }
  // (the rig puts these on the skin first: with_estimated_brows)
  Vec3 brow_inner(int s) const { return brow(s > 0 ? Landmark::brow_inner_L : Landmark::brow_inner_R, "inner"); }
  Vec3 brow_outer(int s) const { return brow(s > 0 ? Landmark::brow_outer_L : Landmark::brow_outer_R, "outer"); }
  Vec3 lip_upper() const {
    return or_else(Landmark::lip_upper_center, mouth_centre() + offset(1, 0, 0.04, 0.03), "above the mouth's centre");
  }
  Vec3 lip_lower() const {
    return or_else(Landmark::lip_lower_center, mouth_centre() + offset(1, 0, -0.05, 0.02), "below the mouth's centre");
  }
  Vec3 world(const Vec3& local) const { return f_.world(local); }
  Vec3 direction(const Vec3& local) const { return f_.world(local) - f_.nose; }
  // The plane through the mouth's corners and its slit's middle (between the
  // lip centres), its normal up; the corners' direction, half their
  // distance, and the lips' height (centre to centre).
  struct Slit {
    Vec3 middle, up, across;
    double half, lips;
  };
  Slit slit() const {
    const Vec3 middle = 0.5 * (lip_upper() + lip_lower()), across = mouth(1) - mouth(-1);
    Vec3 n = across.cross(middle - mouth(-1));
    if (n.norm() < 1e-6 * across.squaredNorm()) n = Vec3::UnitZ().cross(across);
    n.normalize();
    if (n.y() < 0) n = -n;
    return {world(middle), direction(n), direction(across.normalized()), 0.5 * across.norm(),
            (lip_upper() - lip_lower()).norm()};
  }

 private:
  Vec3 or_else(Landmark k, const Vec3& estimate, const char* how, bool reject = false) const {
    if (l_[k].found && !reject) return get(k);
    const std::string line = std::string(landmark_name(k)) + ": estimated " + how;
    bool known = false;
    for (const auto& e : estimated_) known |= e == line;
    if (!known) estimated_.push_back(line);
    return estimate;
  }
  Vec3 brow(Landmark k, const char* corner) const {
    const std::string how = std::string("above the ") + corner + " eye corner" +
                            (l_[k].found ? " (the one found lies on the midline)" : "");
    return or_else(k, proportional_brow(l_, f_, k), how.c_str(), !usable_brow(l_, f_, k));
  }
  const Landmarks& l_;
  const HeadFrame& f_;
  double w_;
  std::vector<std::string>& estimated_;
};

struct Shape {
  double zone_degrees, share, reach, strength;
  double along_skin = 0;
};

LinearMuscle linear(const Face& face, const std::string& name, const Vec3& origin, const Vec3& insertion,
                    const Shape& s) {
  LinearMuscle m;
  m.name = name;
  m.origin = face.world(origin);
  m.insertion = face.world(insertion);
  const double length = (m.insertion - m.origin).norm();
  m.zone_angle = s.zone_degrees * kDeg;
  m.falloff_start = s.share * length;
  m.falloff_end = s.reach * length;
  m.strength = s.strength;
  m.along_skin = s.along_skin;
  return m;
}

// Under the skin: pushed back by kBone along the frame's front.
Vec3 on_bone(const Face& face, const Vec3& p) { return p - Vec3(0, 0, kBone * face.w()); }

void add_side(const Face& face, int s, std::vector<LinearMuscle>& out) {
  const std::string side = s > 0 ? "_L" : "_R";
  auto add = [&](const char* name, const Vec3& origin, const Vec3& insertion, const Shape& shape) {
    out.push_back(linear(face, name + side, on_bone(face, origin), insertion, shape));
  };
  // The lips' own muscles stop at the slit (the corners' muscles act on both
  // lips): the lip centre lies at the edge of the levators' reach, and a
  // reach long enough to raise it on MakeHuman's head and ICT 7409 (0.2-0.4
  // % IOD in disgust) raised the lower lip too, 0.6-1.7 % IOD on ICT 7000,
  // the scan and the MediaPipe mask. Towards the corners the bound gives way
  // by up to kSlitMargin of the lips' height: the sample head's corner vertex
  // lies 2.5 % IOD below the plane, the mask's lower lip centre 2 % below.
  // Past the bound the pull fades out over a tenth of the lips' height
  // (kSlitBand): inside the mouth the lips' lining runs along the plane, and
  // noise of 3e-4 of the head's size put its vertices on either side,
  // moving whole or not at all (ICT 7007's disgust folded 2 triangles
  // there). ICT's artist comparisons do not change.
  const Face::Slit slit = face.slit();
  auto bound = [&](int above) {
    LinearMuscle& m = out.back();
    m.bound_point = slit.middle;
    m.bound_normal = above * slit.up;
    m.bound_across = slit.across;
    m.bound_half = slit.half;
    m.bound_margin = kSlitMargin * slit.lips;
    m.bound_band = kSlitBand * slit.lips;
  };
  const Vec3 mouth = face.mouth(s), up = face.lip_upper(), low = face.lip_lower();
  const Vec3 ear = face.ear_root(s), wing = face.nose_wing(s);
  const Vec3 bi = face.brow_inner(s), bo = face.brow_outer(s), bm = 0.5 * (bi + bo);
  // Zygomatic major (paper 3.1): to the mouth corner, its cone bounded by
  // the nose wing. The paper attaches it at the ear root; the muscle's own
  // origin is the zygomatic bone in front of the ear, below and outside the
  // outer eye corner, and from the ear root the pull runs too far back (on
  // ICT's heads 69 % of the corner's motion went into the face where the
  // artist's smile goes mostly up). The skin moves most at the corner (c =
  // 0.9) and the lips beside it follow.
  const Vec3 cheekbone = lerp(ear, face.eye_outer(s), 0.55) + face.offset(s, 0, -0.08, 0);
  const Vec3 apex = on_bone(face, cheekbone), to_corner = mouth - apex, to_wing = wing - apex;
  const double omega = std::acos(std::clamp(to_corner.normalized().dot(to_wing.normalized()), -1.0, 1.0)) / kDeg;
  add("zygomatic_major", cheekbone, mouth, {std::clamp(omega, 5.0, 40.0), 0.9, 1.3, 0.22});
  // Zygomatic minor: from the cheekbone below the outer eye to the upper lip's outer third.
  add("zygomatic_minor", lerp(ear, face.eye_outer(s), 0.55) + face.offset(s, 0, -0.10, 0), lerp(mouth, up, 0.35),
      {20, 0.7, 1.15, 0.12});
  bound(+1);
  // Levator labii superioris: from below the eye (infraorbital margin) to the
  // upper lip. A 25 degree cone: the lip's centre rises with the rest of it
  // (at 20 degrees an upper lip standing forwards, ICT 7010's, rose 0.4 %
  // IOD in disgust). The centre lies beyond the insertion (1.1 of the
  // length on MakeHuman's head), so the reach is 1.25; at that reach a
  // strength of 0.22 folded 12 triangles in disgust over 176 ICT heads, 0.18
  // (ICT's mouthUpperUp's own size) one.
  add("levator_labii_superioris", face.eye_centre(s) + face.offset(s, 0, -0.07, 0), lerp(up, mouth, 0.4),
      {25, 0.7, 1.25, 0.18});
  bound(+1);
  // Its alaeque nasi part: beside the nose bridge down to the wing (and the lip beneath).
  add("levator_labii_alaeque_nasi", face.eye_inner(s) + face.offset(s, -0.01, -0.03, 0), wing, {18, 0.7, 1.3, 0.18});
  bound(+1);
  // Nasalis (paper: from the nose wing and tip): across the side of the nose.
  add("nasalis", wing + face.offset(s, 0.03, -0.01, 0), lerp(wing, face.nose_tip(), 0.5) + face.offset(s, 0, 0.03, 0),
      {25, 0.6, 1.2, 0.10});
  // Risorius: from the cheek's side at mouth height (the masseter's fascia).
  add("risorius", mouth + face.offset(s, 0.22, 0, -0.12), mouth, {15, 0.75, 1.15, 0.20});
  // Buccinator: shorter and deeper, along the cheek to the corner.
  add("buccinator", mouth + face.offset(s, 0.12, 0, -0.10), mouth, {12, 0.7, 1.1, 0.30});
  // The modiolus: not a muscle but the knot beside the mouth's corner where
  // the buccinator, the risorius, the zygomatics and the orbicularis oris
  // meet. Drawn sideways by one side's cheek muscles it carries the whole
  // orbicularis ring, both lips and both corners, with it (ARKit's
  // mouthLeft: ICT's artist's slides the mouth 13-17 % IOD sideways from
  // the nose's base to the chin). The risorius and buccinator alone move
  // only their own corner: cosine 0.14 with the artist's, this 0.78. Its
  // insertion is the mouth's centre, its cone (50 degrees) covers the lips
  // and the skin round them, and its pull reaches past the other corner
  // (2.2 of its length); fitted on ICT 7000-7003.
  add("modiolus", mouth + face.offset(s, 0.20, 0.03, -0.05), face.mouth_centre(), {50, 1.2, 2.2, 0.30});
  // Depressor anguli oris: from the jaw's edge below the corner.
  add("depressor_anguli_oris", mouth + face.offset(s, 0.05, -0.17, 0), mouth, {18, 0.75, 1.15, 0.20});
  // Depressor labii inferioris: from the jaw below the lower lip's outer part.
  // A 30 degree cone reaching 1.4 of its length, at 0.30: the lower lip goes
  // down as a whole, as in ICT's mouthLowerDown (an 18 degree cone reaching
  // 1.15 moved 40-75 vertices of ICT's lip; cosine 0.21, now 0.41).
  const Vec3 lower_third = lerp(low, mouth, 0.4);
  add("depressor_labii_inferioris", lower_third + face.offset(s, 0, -0.13, 0), lower_third, {30, 0.7, 1.4, 0.30});
  bound(-1);
  // Mentalis: from the mandible's incisive fossa, behind the lower lip, down
  // into the chin's skin: it lifts the chin's pad, and the lower lip on it,
  // as a whole (ICT's artist's mouthShrugLower: 10-12 % IOD up over the
  // whole chin and lower lip, 2-5 % forwards). On the skin (where the rig
  // snaps the ends) the origin lies above the slit: Waters' pull is zero at
  // its origin, and from the lower lip, it left that lip still. The pull is
  // its sum with the other side's. It used to run the other way, from the
  // chin's bottom up to under the lip, and so pulled the chin's skin down
  // (mouthShrugLower's cosine with ICT's -0.26; now 0.57).
  add("mentalis", low + face.offset(s, 0.03, 0.06, 0.02), low + face.offset(s, 0.03, -0.22, 0), {60, 1.0, 1.5, 0.15});
  bound(-1);
  // Frontalis: from the scalp's aponeurosis high on the forehead down to the
  // brow; inner, middle (major) and outer bellies, and a secondary one that
  // lifts the forehead's skin above the brow between inner and middle.
  // Wide cones: the bellies overlap into one sheet, so the brow rises as a
  // whole instead of in three kinks. The skin moves most at the brow itself
  // (c = 1) and the upper lid below it follows (reach 1.4).
  // The frontalis has no bony origin: it pulls the skin up over the skull's
  // curve, not along the chord to its origin, which dives into the head
  // (on ICT's heads 46-55 % of the straight pull's motion went across the
  // skin, 27-42 % of the artist's browInnerUp). Bending the pull halfway to
  // the skin (kSkullSlide) brought browInnerUp's cosine from 0.726 to 0.760
  // (mean over ICT 7000-7011, least 0.688 -> 0.732; over 7100-7109, not
  // used to choose it, 0.728 -> 0.762, least 0.743). Bent fully (by each
  // vertex's own normal, measured in Python): 0.740, least 0.676 (the
  // brow's skin does ride forwards a little over the ridge).
  constexpr double kSkullSlide = 0.5;
  const Shape brow_lift{40, 1.0, 1.4, 0.10, kSkullSlide};
  add("frontalis_inner", bi + face.offset(s, 0, 0.28, -0.03), bi, brow_lift);
  add("frontalis_major", bm + face.offset(s, 0, 0.28, -0.03), bm, brow_lift);
  add("frontalis_outer", bo + face.offset(s, -0.02, 0.26, -0.03), bo, {40, 1.0, 1.4, 0.18, kSkullSlide});
  const Vec3 between = lerp(bi, bm, 0.5);
  add("frontalis_secondary", between + face.offset(s, 0, 0.20, -0.02), between + face.offset(s, 0, 0.04, 0),
      {20, 0.7, 1.2, 0.10, kSkullSlide});
  // Corrugator: from the bone at the nose's root, medial to and below the
  // inner brow, to the brow's inner end (moving most there, c = 1; its cone
  // covers the brow's inner half): draws the brows together and down. Short:
  // it moves the brow's inner end about a fifth of its length. On the
  // midline, where the skin snap keeps it (muscle_rig): placed beside it,
  // the nearest skin vertex to a point in front of the nose's hollow root
  // lay up the brow's slope, lateral of where it was put (ICT 7011's right
  // inner brow then moved in 0.2 % IOD in anger; now 1.2-4.1 % on every head
  // checked), and a brow found near the midline (ICT 7010's left, 0.5 cm
  // from it) would be drawn outwards.
  const Vec3 root(0.0, bi.y() - 0.03 * face.w(), bi.z());
  add("corrugator", root, bi, {35, 1.0, 1.4, 0.20});
  // Depressor supercilii, standing in for the orbital orbicularis oculi as
  // well: from the orbit's medial rim, beside the nose's bridge at about the
  // inner eye corner's height (0.12 W below the brow's inner end and 0.02 W
  // nearer the midline), to the brow's middle: lowers the brow, its outer
  // part inwards too (the corrugator alone moves only the brow's inner
  // end). Its cone (70 degrees, reaching 3 times its length from the fall-
  // off's start at 1.6) takes in the forehead above, which ICT's artist's
  // browDown lowers and draws in with the brow, 3-5 % IOD. It pulls along
  // the skin (as the frontalis does, with the skin's normals at the scale
  // of the sliding muscles its size): pulled straight, the brow went down
  // and into the head, where the artist's bulges forwards over the eye.
  // The origin follows the brow, not the eye's corner: ICT's brows begin
  // half as far from the midline as the eyes' inner corners, and from
  // above the corner the pull drew the inner brow outwards, against the
  // corrugator (ICT 7009 decimated to 15 %, whose brow is found nearer
  // still: out 1.6 % IOD in anger). ARKit's browDown against ICT's (ICT
  // 7000-7011, mean): cosine 0.27 pulled straight from above the corner,
  // 0.66 along the skin, 0.80 from here (0.70-0.73 from 0.06 W below the
  // brow, 0.82 from 0.14 W); strength 0.14, the artist's size.
  add("depressor_supercilii", bi + face.offset(s, -0.02, -0.12, 0), bm, {70, 1.6, 3.0, 0.14, 1.0});
  // That cone is for the forehead; it would reach round the temple to
  // behind the ear where the brows lie far apart or the bridge is long
  // (ICT 9100_73, brows estimated: anger moved the skin behind the ear 0.17
  // % IOD). Its pull fades out from kTempleDepth behind the outer brow over
  // as much again.
  LinearMuscle& m = out.back();
  m.bound_point = face.world(bo - face.offset(s, 0, 0, kTempleDepth));
  m.bound_normal = face.direction(Vec3::UnitZ());
  m.bound_across = face.direction(Vec3::UnitX());
  m.bound_band = kTempleDepth * face.w();
}

SphincterMuscle sphincter(const Face& face, const std::string& name, const Vec3& centre, const Vec3& across,
                          const Vec3& towards_y, double lx, double ly, double depth, double strength) {
  SphincterMuscle m;
  m.name = name;
  m.centre = face.world(centre);
  const Vec3 x_axis = (face.world(centre + across) - m.centre).normalized();
  Vec3 y_axis = face.world(centre + towards_y) - m.centre;
  y_axis = (y_axis - y_axis.dot(x_axis) * x_axis).normalized();
  m.axis_x = x_axis;
  m.axis_y = y_axis;
  m.lx = lx;
  m.ly = ly;
  m.depth = depth;
  m.strength = strength;
  return m;
}

}  // namespace

FaceMuscles place_face_muscles(const Landmarks& landmarks, const HeadFrame& f) {
  FaceMuscles out;
  const Face face(landmarks, f, out.estimated);
  for (int s : {+1, -1}) add_side(face, s, out.linear);
  // Procerus, on the midline: from the nose bridge up into the skin between
  // the brows (it lowers the glabella: anger, disgust). The midline skin
  // there stands about 0.03 W in front of the brows' inner ends (the
  // landmarks nearest it), the bridge's bone a little behind that.
  const Vec3 brows = 0.5 * (face.brow_inner(1) + face.brow_inner(-1));
  const Vec3 bridge(0, face.eye_inner(1).y() - 0.01 * face.w(), brows.z() + 0.03 * face.w());
  const Vec3 glabella(0, brows.y() + 0.02 * face.w(), brows.z() + 0.03 * face.w());
  out.linear.push_back(linear(face, "procerus", on_bone(face, bridge), glabella, {20, 0.7, 1.15, 0.15}));
  // Orbicularis oris (paper 3.2): centre between the mouth corners, lx half
  // their distance, ly to the upper lip's centre; widened by 1.3, or the
  // lips' own outer border (which lies on the ellipse) would not move.
  const Vec3 c = face.mouth_centre();
  const double half = 0.5 * (face.mouth(1) - face.mouth(-1)).norm();
  out.sphincters.push_back(sphincter(face, "orbicularis_oris", c, face.mouth(1) - c, face.lip_upper() - c, 1.3 * half,
                                     1.3 * (face.lip_upper() - c).norm(), 0.08 * face.w(), 0.3));
  // Its outer part (pars peripheralis) purses the lips forwards: a pucker,
  // a funnel, the rounded vowels. In the plane alone (Waters) the lips only
  // narrow, and slide back towards the centre, which lies behind them: our
  // mouthPucker then had a cosine of 0.04 with ICT's artist's, whose lips
  // move mostly forwards (about 10 % IOD within the mouth corners). Its
  // plane is the face's (not tilted to the upper lip as the inner part's:
  // pulled in that plane, the nose's base slid down into the upper lip and
  // folded on noisy heads); it reaches 1.6 times as far (to the nose's base
  // and the chin) and twice as deep. Its pull and push were fitted by least
  // squares to the artist's mouthPucker on ICT 7000, 7003, 7006 and 7009:
  // cosine 0.88 (mouthFunnel 0.80).
  constexpr double kPeripheral = 1.6;
  SphincterMuscle peripheral =
      sphincter(face, "orbicularis_oris_peripheral", c, face.mouth(1) - c, Vec3(0, face.w(), 0), kPeripheral * 1.3 * half,
                kPeripheral * 1.3 * std::abs(face.lip_upper().y() - c.y()), 2 * 0.08 * face.w(), 0.33);
  peripheral.forward = f.front.normalized();
  peripheral.protrusion = 0.24 * peripheral.lx;
  out.sphincters.push_back(peripheral);
  // Orbicularis oculi: around each eye, out to the brow and the cheek.
  for (int s : {+1, -1}) {
    const Vec3 e = face.eye_centre(s);
    const double lx = 0.8 * (face.eye_outer(s) - face.eye_inner(s)).norm();
    out.sphincters.push_back(sphincter(face, s > 0 ? "orbicularis_oculi_L" : "orbicularis_oculi_R", e,
                                       face.eye_outer(s) - e, Vec3(0, face.w(), 0), lx, 0.75 * lx, 0.06 * face.w(),
                                       0.25));
  }
  out.placed = landmarks;
  auto put = [&](Landmark k, const Vec3& local) {
    LandmarkPoint& p = out.placed[k];
    const Vec3 at = face.world(local);
    if (p.found && (p.position - at).norm() <= 1e-12 * face.w()) return;
    p = estimated_at(at);
  };
  for (int s : {+1, -1}) {
    put(s > 0 ? Landmark::ear_root_L : Landmark::ear_root_R, face.ear_root(s));
    put(s > 0 ? Landmark::nose_wing_L : Landmark::nose_wing_R, face.nose_wing(s));
    put(s > 0 ? Landmark::brow_inner_L : Landmark::brow_inner_R, face.brow_inner(s));
    put(s > 0 ? Landmark::brow_outer_L : Landmark::brow_outer_R, face.brow_outer(s));
  }
  put(Landmark::lip_upper_center, face.lip_upper());
  put(Landmark::lip_lower_center, face.lip_lower());
  return out;
}

}  // namespace facerig
