// Muscles placed from landmarks: the paper's rules, symmetry, scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "facerig/face_muscles.hpp"

namespace facerig {
namespace {

// A symmetric face in a frame with left +X, up +Y, front +Z, width 16 cm:
// landmark positions (left side; the right side mirrors x).
Landmarks face_landmarks(double scale = 1.0, bool ears = true) {
  const std::map<Landmark, Vec3> left = {
      {Landmark::mouth_corner_L, {2.4, -3.8, -1.6}}, {Landmark::eye_outer_L, {4.4, 3.2, -2.2}},
      {Landmark::eye_inner_L, {1.5, 3.1, -1.4}},     {Landmark::nose_wing_L, {1.7, -0.6, -1.5}},
      {Landmark::ear_root_L, {7.4, 0.6, -8.5}},      {Landmark::jaw_hinge_L, {7.0, -2.0, -8.0}},
      {Landmark::brow_inner_L, {1.3, 4.4, -1.0}},    {Landmark::brow_outer_L, {5.0, 4.6, -2.6}},
      {Landmark::lip_corner_L, {2.4, -3.8, -1.6}}};
  Landmarks l;
  auto set = [&](Landmark k, const Vec3& p) {
    l[k].found = true;
    l[k].position = scale * p;
  };
  for (const auto& [k, p] : left) {
    if (!ears && (k == Landmark::ear_root_L || k == Landmark::jaw_hinge_L)) continue;
    set(k, p);
    set(static_cast<Landmark>(static_cast<int>(k) + 1), Vec3(-p.x(), p.y(), p.z()));  // every _R follows its _L
  }
  set(Landmark::nose_tip, Vec3::Zero());
  set(Landmark::lip_upper_center, {0, -3.2, -0.6});
  set(Landmark::lip_lower_center, {0, -4.6, -0.9});
  return l;
}

// The muscle of that name in the list (nullptr when there is none).
template <class Muscle>
const Muscle* named(const std::vector<Muscle>& list, const std::string& name) {
  const auto it = std::find_if(list.begin(), list.end(), [&](const Muscle& m) { return m.name == name; });
  return it == list.end() ? nullptr : &*it;
}

HeadFrame frame(double scale = 1.0) {
  HeadFrame f;
  f.width = 16 * scale;
  return f;
}

TEST(FaceMuscles, ThirtyFiveLinearAndFourSphinctersNamedBySide) {
  const FaceMuscles m = place_face_muscles(face_landmarks(), frame());
  EXPECT_EQ(m.linear.size(), 35u);
  EXPECT_EQ(m.sphincters.size(), 4u);
  EXPECT_TRUE(m.estimated.empty());
  std::set<std::string> names;
  for (const auto& x : m.linear) names.insert(x.name);
  for (const auto& x : m.sphincters) names.insert(x.name);
  EXPECT_EQ(names.size(), 39u);  // no two alike
  for (const char* n : {"zygomatic_major_L", "zygomatic_major_R", "frontalis_inner_L", "corrugator_R", "mentalis_L",
                        "procerus", "modiolus_L", "orbicularis_oris", "orbicularis_oris_peripheral", "orbicularis_oculi_L",
                        "orbicularis_oculi_R"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(FaceMuscles, LeftAndRightMirrorEachOther) {
  const FaceMuscles m = place_face_muscles(face_landmarks(), frame());
  std::map<std::string, const LinearMuscle*> by_name;
  for (const auto& x : m.linear) by_name[x.name] = &x;
  auto mirror = [](const Vec3& p) { return Vec3(-p.x(), p.y(), p.z()); };
  int pairs = 0;
  for (const auto& x : m.linear) {
    if (x.name.size() < 2 || x.name.substr(x.name.size() - 2) != "_L") continue;
    const LinearMuscle& r = *by_name.at(x.name.substr(0, x.name.size() - 2) + "_R");
    EXPECT_TRUE(mirror(x.origin).isApprox(r.origin, 1e-12)) << x.name;
    EXPECT_TRUE(mirror(x.insertion).isApprox(r.insertion, 1e-12)) << x.name;
    EXPECT_NEAR(x.zone_angle, r.zone_angle, 1e-12) << x.name;
    ++pairs;
  }
  EXPECT_EQ(pairs, 17);
}

TEST(FaceMuscles, ZygomaticMajorFollowsThePaper) {
  const Landmarks l = face_landmarks();
  const FaceMuscles m = place_face_muscles(l, frame());
  const LinearMuscle& z = m.linear.front();
  ASSERT_EQ(z.name, "zygomatic_major_L");
  // From the cheekbone (on the bone, a little under the skin: in front of
  // the ear root, below and outside the outer eye corner) to the mouth corner.
  const Vec3 ear = l[Landmark::ear_root_L].position, eye = l[Landmark::eye_outer_L].position;
  EXPECT_GT(z.origin.z(), ear.z());
  EXPECT_LT(z.origin.z(), eye.z());
  EXPECT_GT(z.origin.x(), eye.x());
  EXPECT_LT(z.origin.x(), ear.x());
  EXPECT_LT(z.origin.y(), eye.y());
  EXPECT_TRUE(z.insertion.isApprox(l[Landmark::mouth_corner_L].position));
  // The cone reaches the nose wing: its angle is the wing's angle from the muscle.
  const Vec3 a = (z.insertion - z.origin).normalized(), b = (l[Landmark::nose_wing_L].position - z.origin).normalized();
  EXPECT_NEAR(z.zone_angle, std::acos(a.dot(b)), 1e-9);
  // Fall-off from c = 0.9 of the length; the corner itself moves towards the cheekbone.
  const double length = (z.insertion - z.origin).norm();
  EXPECT_NEAR(z.falloff_start, 0.9 * length, 1e-9);
  Points at(1, 3);
  at.row(0) = z.insertion.transpose();
  const MuscleField f = linear_field(z, at);
  ASSERT_EQ(f.vertices.size(), 1u);
  EXPECT_GT(f.displacement[0].dot(z.origin - z.insertion), 0);
}

TEST(FaceMuscles, OrbicularisOrisSpansTheMouth) {
  const Landmarks l = face_landmarks();
  const FaceMuscles m = place_face_muscles(l, frame());
  const SphincterMuscle& o = m.sphincters.front();
  ASSERT_EQ(o.name, "orbicularis_oris");
  const Vec3 c = 0.5 * (l[Landmark::mouth_corner_L].position + l[Landmark::mouth_corner_R].position);
  EXPECT_TRUE(o.centre.isApprox(c));
  EXPECT_NEAR(o.lx, 1.3 * 2.4, 1e-9);
  EXPECT_NEAR(o.ly, 1.3 * (l[Landmark::lip_upper_center].position - c).norm(), 1e-9);
  EXPECT_NEAR(std::abs(o.axis_x.x()), 1.0, 1e-12);
  EXPECT_NEAR(o.axis_x.dot(o.axis_y), 0.0, 1e-12);
}

TEST(FaceMuscles, TheOuterOrbicularisOrisPursesTheLipsForwards) {
  const Landmarks l = face_landmarks();
  const HeadFrame f = frame();
  const FaceMuscles m = place_face_muscles(l, f);
  const SphincterMuscle& inner = m.sphincters.front();
  const SphincterMuscle* outer = named(m.sphincters, "orbicularis_oris_peripheral");
  ASSERT_NE(outer, nullptr);
  // Around the same centre, in the face's plane (not tilted towards the
  // upper lip as the inner part), reaching further: past the mouth corners
  // and the upper lip, and deeper.
  EXPECT_TRUE(outer->centre.isApprox(inner.centre));
  EXPECT_NEAR(outer->axis_y.dot(f.up), 1.0, 1e-9);
  EXPECT_GT(outer->lx, inner.lx);
  EXPECT_GT(outer->ly, 1.3 * std::abs((l[Landmark::lip_upper_center].position - inner.centre).dot(f.up)));
  EXPECT_GT(outer->depth, inner.depth);
  // The lips' centre moves forwards, along the face's front, by a share of
  // the mouth's size; the inner part does not push at all.
  EXPECT_TRUE(outer->forward.isApprox(f.front.normalized()));
  EXPECT_GT(outer->protrusion, 0.1 * inner.lx);
  EXPECT_LT(outer->protrusion, inner.lx);
  EXPECT_EQ(inner.protrusion, 0);
  Points at(1, 3);
  at.row(0) = l[Landmark::lip_upper_center].position.transpose();
  const MuscleField field = sphincter_field(*outer, at);
  ASSERT_EQ(field.vertices.size(), 1u);
  EXPECT_GT(field.displacement[0].dot(f.front), 0.5 * field.displacement[0].norm());
}

// The linear muscle of that name on face_landmarks() in frame().
LinearMuscle placed_linear(const std::string& name) {
  const FaceMuscles m = place_face_muscles(face_landmarks(), frame());
  const LinearMuscle* found = named(m.linear, name);
  if (!found) throw std::runtime_error("no muscle " + name);
  return *found;
}

// The muscle reaches every point and moves each mostly (more than `share`
// of its motion) along `direction`; its field there.
MuscleField expect_moves_along(const LinearMuscle& m, const std::vector<Vec3>& points, const Vec3& direction,
                               double share) {
  Points at(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t k = 0; k < points.size(); ++k) at.row(static_cast<Eigen::Index>(k)) = points[k].transpose();
  const MuscleField field = linear_field(m, at);
  EXPECT_EQ(field.vertices.size(), points.size()) << m.name;
  for (const Vec3& d : field.displacement) EXPECT_GT(d.dot(direction), share * d.norm()) << m.name;
  return field;
}

TEST(FaceMuscles, TheMentalisLiftsTheChinAndTheLowerLipOnIt) {
  // (it pulled the chin's skin down once, its ends the wrong way round)
  const Landmarks l = face_landmarks();
  const HeadFrame f = frame();
  const LinearMuscle mentalis = placed_linear("mentalis_L");
  EXPECT_GT((mentalis.origin - mentalis.insertion).dot(f.up), 0);
  const Vec3 lip = l[Landmark::lip_lower_center].position, aside = 0.03 * f.width * f.left;
  expect_moves_along(mentalis, {lip - 0.03 * f.width * f.up + aside, lip - 0.12 * f.width * f.up + aside}, f.up, 0.5);
}

TEST(FaceMuscles, TheModiolusSlidesTheWholeMouthToItsSide) {
  // Both corners and both lips' centres move to the subject's left.
  const Landmarks l = face_landmarks();
  expect_moves_along(placed_linear("modiolus_L"),
                     {l[Landmark::mouth_corner_L].position, l[Landmark::mouth_corner_R].position,
                      l[Landmark::lip_upper_center].position, l[Landmark::lip_lower_center].position},
                     frame().left, 0.7);
}

TEST(FaceMuscles, TheDepressorSuperciliiLowersTheBrowAndDrawsItIn) {
  // Wherever the brow's inner end is found, above the eye's inner corner or
  // nearer the midline (ICT's brows begin about halfway), both its ends move
  // down and not outwards: from above the corner the pull once drew a brow
  // found near the midline outwards, against the corrugator.
  const HeadFrame f = frame();
  for (double inner_x : {1.5, 0.75, 0.5}) {
    SCOPED_TRACE(inner_x);
    Landmarks l = face_landmarks();
    l[Landmark::brow_inner_L].position.x() = inner_x;
    const FaceMuscles m = place_face_muscles(l, f);
    const LinearMuscle* found = named(m.linear, "depressor_supercilii_L");
    ASSERT_NE(found, nullptr);
    LinearMuscle straight = *found;  // its pull before the rig bends it along the skin
    straight.along_skin = 0;
    const Vec3 inner = l[Landmark::brow_inner_L].position, outer = l[Landmark::brow_outer_L].position;
    for (const Vec3& d : expect_moves_along(straight, {inner, 0.5 * (inner + outer)}, -f.up, 0.5).displacement)
      EXPECT_GE(d.dot(-f.left), 0);
  }
}

TEST(FaceMuscles, TheBrowDepressorStopsShortOfTheTemple) {
  // Its cone, wide and long for the forehead, would reach round the temple
  // to behind the ear (ICT 9100_73 with its brows estimated): the brow and
  // the forehead over it move, the side of the head behind them does not.
  const Landmarks l = face_landmarks();
  const HeadFrame f = frame();
  LinearMuscle m = placed_linear("depressor_supercilii_L");
  m.along_skin = 0;  // (straight: no skin's normals here)
  const Vec3 brow = l[Landmark::brow_outer_L].position, behind = brow - 0.25 * f.width * f.front;
  LinearMuscle unbound = m;
  unbound.bound_normal = Vec3::Zero();
  Points at(2, 3);
  at << brow.transpose(), behind.transpose();
  EXPECT_EQ(linear_field(unbound, at).vertices, (std::vector<int>{0, 1}));
  EXPECT_EQ(linear_field(m, at).vertices, (std::vector<int>{0}));
}

TEST(FaceMuscles, TheLipsOwnMusclesStopAtTheSlit) {
  // The upper lip's muscles leave the lower lip's centre still, the lower
  // lip's the upper's; both reach past the slit by its corners, where the
  // lips meet. The corners' muscles are not bound.
  const Landmarks l = face_landmarks();
  const FaceMuscles m = place_face_muscles(l, frame());
  const Vec3 upper = l[Landmark::lip_upper_center].position, lower = l[Landmark::lip_lower_center].position;
  auto reaches = [](const LinearMuscle& x, const Vec3& p) {
    const double t = std::min(1.0, std::abs((p - x.bound_point).dot(x.bound_across)) / x.bound_half);
    return (p - x.bound_point).dot(x.bound_normal) >= -x.bound_margin * t * t;
  };
  std::set<std::string> bound;
  for (const LinearMuscle& x : m.linear) {
    // (the brow depressor's bound is the temple's: its own test)
    if (x.bound_normal.squaredNorm() == 0 || x.name.find("depressor_supercilii") == 0) continue;
    bound.insert(x.name.substr(0, x.name.size() - 2));
    const bool of_upper = reaches(x, upper);
    EXPECT_NE(of_upper, reaches(x, lower)) << x.name;
    EXPECT_TRUE(reaches(x, l[Landmark::mouth_corner_L].position)) << x.name;
    EXPECT_TRUE(reaches(x, l[Landmark::mouth_corner_R].position)) << x.name;
    EXPECT_EQ(of_upper, x.name.find("levator") == 0 || x.name.find("zygomatic_minor") == 0) << x.name;
  }
  EXPECT_EQ(bound, (std::set<std::string>{"levator_labii_superioris", "levator_labii_alaeque_nasi", "zygomatic_minor",
                                          "depressor_labii_inferioris", "mentalis"}));
}

TEST(FaceMuscles, EverythingScalesWithTheHead) {
  const FaceMuscles a = place_face_muscles(face_landmarks(1.0), frame(1.0));
  const FaceMuscles b = place_face_muscles(face_landmarks(10.0), frame(10.0));
  for (size_t i = 0; i < a.linear.size(); ++i) {
    EXPECT_TRUE((10.0 * a.linear[i].origin).isApprox(b.linear[i].origin, 1e-9)) << a.linear[i].name;
    EXPECT_NEAR(10.0 * a.linear[i].falloff_end, b.linear[i].falloff_end, 1e-9);
    EXPECT_NEAR(a.linear[i].zone_angle, b.linear[i].zone_angle, 1e-12);
    EXPECT_EQ(a.linear[i].strength, b.linear[i].strength);
  }
}

TEST(FaceMuscles, MissingEarsAreEstimatedMissingEyesAreRefused) {
  const FaceMuscles m = place_face_muscles(face_landmarks(1.0, false), frame());
  EXPECT_EQ(m.linear.size(), 35u);
  ASSERT_EQ(m.estimated.size(), 2u);  // each ear root, once
  EXPECT_NE(m.estimated[0].find("ear_root"), std::string::npos);
  Landmarks l = face_landmarks();
  l[Landmark::eye_outer_R].found = false;
  l[Landmark::eye_outer_R].reason = "no eye opening found near the eye seed";
  EXPECT_THROW(place_face_muscles(l, frame()), InputError);
}

}  // namespace
}  // namespace facerig
