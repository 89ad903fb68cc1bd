#pragma once
// A face drawn on a ball: radius 8, left +X, up +Y, front +Z, the 21
// landmarks on its front in mirrored pairs. The rig tests (test_face_rig.cpp)
// and the fuzz seeds (native/fuzz/make_corpus.cpp) build rigs on it.
#include <cmath>
#include <utility>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"

namespace facerig::testing {

// The point of the ball's front at (x, y).
inline Vec3 on_ball(double x, double y) { return {x, y, std::sqrt(64 - x * x - y * y)}; }

// The ball's frame: the nose tip in front, 16 wide.
inline HeadFrame ball_face_frame() {
  HeadFrame f;
  f.width = 16;
  f.nose = Vec3(0, 0, 8);
  return f;
}

// The landmarks; `lean` moves the left side's (not their mirror images) by
// that much along +X, for asymmetric faces.
inline Landmarks ball_face_landmarks(double lean = 0.0) {
  Landmarks l;
  auto set = [&](Landmark k, const Vec3& p) {
    l[k].found = true;
    l[k].position = p;
  };
  const std::pair<Landmark, Vec3> left[] = {
      {Landmark::mouth_corner_L, on_ball(2.4, -3.4)}, {Landmark::eye_outer_L, on_ball(4.0, 2.0)},
      {Landmark::eye_inner_L, on_ball(1.4, 2.0)},     {Landmark::nose_wing_L, on_ball(1.4, -0.8)},
      {Landmark::ear_root_L, {7.8, 0.3, -1.5}},       {Landmark::jaw_hinge_L, {7.2, -1.5, -1.5}},
      {Landmark::brow_inner_L, on_ball(1.3, 3.2)},    {Landmark::brow_outer_L, on_ball(4.4, 3.3)}};
  for (const auto& [k, p] : left) {
    set(k, p + Vec3(lean, 0, 0));
    set(static_cast<Landmark>(static_cast<int>(k) + 1), Vec3(-p.x(), p.y(), p.z()));
  }
  set(Landmark::nose_tip, Vec3(0, 0, 8));
  set(Landmark::lip_upper_center, on_ball(0, -3.0));
  set(Landmark::lip_lower_center, on_ball(0, -3.9));
  return l;
}

}  // namespace facerig::testing
