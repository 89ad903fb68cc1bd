#pragma once
// The lips' centres where no texture showed them, from the shape of the
// mouth on the midline. The jaw opens along the slit between them and the
// lips' muscles stop at it; without them the jaw was cut through the mouth
// corners' middle, which lies behind and off the slit (untextured ICT heads'
// jawOpen against the artist's: cosine 0.776, least 0.685; with the
// reference lip centres 0.866, as textured).
#include <string>
#include <vector>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"

namespace facerig {

// The landmarks with lip_upper_center and lip_lower_center estimated where
// missing. The skin's (skin: per vertex) profile on the frame's midline
// round the mouth corners' height, from rays cast forwards from deep behind
// the mouth: the slit is its sharpest crease there (or a gap, where the
// mouth is open), each lip's crest the most forward point within reach of
// it, and the centres (the red lip's borders) lie a little beyond the
// crests, up for the upper lip, down for the lower. Each estimate is a point
// of the skin (found, vertex -1, confidence 0, reason "estimated") with a
// line in `notes`. Where the profile shows no crease between two crests (a
// ball, a mask cut off at the mouth) the landmarks come back as they were.
// The mouth corners must be found.
Landmarks with_estimated_lips(const Mesh& mesh, const std::vector<char>& skin, const Landmarks& landmarks,
                              const HeadFrame& frame, std::vector<std::string>& notes);

}  // namespace facerig
