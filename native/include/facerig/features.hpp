#pragma once
// The feature finders of the geometric search, one per facial part. Each
// places its seeds, grows its regions, tests and clusters candidates and
// writes its landmarks (or a reason they are missing).
#include "facerig/search.hpp"

namespace facerig {

void find_eye_corners(const SearchContext& ctx, Landmarks& out);    // eye_inner_*, eye_outer_*
void find_mouth_corners(const SearchContext& ctx, Landmarks& out);  // mouth_corner_*
void find_nose(const SearchContext& ctx, Landmarks& out);           // nose_tip, nose_wing_*
void find_ears(const SearchContext& ctx, Landmarks& out);           // ear_root_*, jaw_hinge_*

}  // namespace facerig
