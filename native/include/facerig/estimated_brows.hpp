#pragma once
// The brow ends where no texture showed them: estimated by the face's
// proportions from the eye corners, then put on the skin. The muscles of the
// forehead and the brow (frontalis, corrugator, depressor supercilii,
// procerus) are placed from them, and a brow estimated in front of or behind
// the skin snaps to whatever skin lies nearest: on a brow ridge standing
// forwards that was the upper lid, whose skin the frontalis then pulled up
// against a blink (untextured ICT heads folded the lid).
#include <string>
#include <vector>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"

namespace facerig {

// Where brow end `brow` (one of the four brow landmarks) lies by the face's
// proportions, in frame-local coordinates (left, up, front from the nose
// tip): beside and above its eye corner (inner brow: the inner corner) by
// offsets in head widths. Needs that eye corner found.
Vec3 proportional_brow(const Landmarks& landmarks, const HeadFrame& frame, Landmark brow);

// Whether a brow end found can place muscles: an inner end nearer the
// midline than a quarter of its inner eye corner's distance from it (faint
// photo brows whose colour runs together over the glabella) would put both
// corrugators on the midline. A missing one is not usable.
bool usable_brow(const Landmarks& landmarks, const HeadFrame& frame, Landmark brow);

// The landmarks with every brow end that is not usable estimated: its
// proportional place carried out to the skin (skin: per vertex, as
// skin_of_frame gives it) along the ray from deep behind the eyes (found,
// vertex -1, confidence 0, reason "estimated"; where the ray meets no skin,
// the proportional place itself). One line in `notes` for each, saying how.
// The eye corners must be found (with_eye_corners sees to it).
Landmarks with_estimated_brows(const Mesh& mesh, const std::vector<char>& skin, const Landmarks& landmarks,
                               const HeadFrame& frame, std::vector<std::string>& notes);

}  // namespace facerig
