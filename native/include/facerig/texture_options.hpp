#pragma once
// The tunables of the texture search (see texture_landmarks.hpp).
#include <utility>
#include <vector>

namespace facerig {

// Every tunable of the texture search; lengths are fractions of the head's
// width, offsets (left, up) from the nose tip as in GeometricOptions.
struct TextureOptions {
  // The head's own skin: patches on both cheeks (under the eyes, beside the
  // nose) and on the forehead.
  double cheek_x = 0.17, cheek_y = -0.05, forehead_y = 0.40, skin_radius = 0.06;
  double lip_radius = 0.22;    // lips: region around the mouth's centre
  double brow_rise = 0.10;     // brows: seed this far above the eye's centre,
  double brow_radius = 0.20;   // region of this radius,
  double brow_clearance = 0.03;  // searched only this far above the eye's corners
  // A vertex belongs to a class when that class's log density beats every
  // other class's (skin, lips, brows) by this much.
  double class_margin = 2.0;
  double smooth_rings = 1;  // colours averaged over this many vertex rings first (noise)
  // Morphology: close (fill holes and notches), then open (remove specks and
  // spurs). Brows are not opened: a brow's tail is a stroke one or two
  // vertices wide that opening would erase.
  double close_rings = 1, lip_open_rings = 1, brow_open_rings = 0;
  double weak_rings = 3;  // then spread this many rings into vertices the class wins without the margin
  double end_cap = 0.02;  // a brow end: the centre of the stroke's last stretch this long
  double midline_band = 0.02;  // lip centres: contour points this close to the midline
  // Mouth corners: the geometric and the colour corner are averaged when
  // they lie within this of each other; otherwise the more confident wins.
  double corner_agreement = 0.05;
};
const std::vector<std::pair<const char*, double TextureOptions::*>>& texture_option_fields();

}  // namespace facerig
