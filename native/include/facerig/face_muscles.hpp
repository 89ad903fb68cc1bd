#pragma once
// The face's muscles placed from its landmarks (paper section 3.1 and 3.2):
// 30 linear muscles (15 a side) and 3 sphincters, named <muscle>_L / _R
// (the subject's sides) or, on the midline, plainly.
#include <string>
#include <vector>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/muscle_models.hpp"

namespace facerig {

struct FaceMuscles {
  std::vector<LinearMuscle> linear;
  std::vector<SphincterMuscle> sphincters;
  // Landmarks the placement had to estimate (missing ones: a face mask has no
  // ears, an untextured head no brows or lip centres), each with how.
  std::vector<std::string> estimated;
  // The landmarks as placed: the given ones, and those the placement
  // estimated (found = true, reason "estimated").
  Landmarks placed;
};

// Every muscle from the 21 landmarks in the head frame `f`; all lengths are
// fractions of the head's width or of the muscle's own length (the constants
// and their reasons are in face_muscles.cpp). A landmark that is missing is
// estimated from the others and the frame (see FaceMuscles::estimated);
// throws InputError when the eye or mouth corners are missing, which every
// muscle depends on.
FaceMuscles place_face_muscles(const Landmarks& landmarks, const HeadFrame& f);

}  // namespace facerig
