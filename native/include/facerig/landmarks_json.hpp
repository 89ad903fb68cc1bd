#pragma once
// The landmark file format of ../shared/data/landmarks.md, as JSON text.
#include <string>

#include "facerig/landmarks.hpp"

namespace facerig {

// {"mesh", "units", "landmarks": {name: {"xyz", "vertex", "confidence"} | null},
//  "reasons": {name: why null}, "frame": {...}, "timings_ms": {...}}
std::string detection_to_json(const Detection& d, const std::string& mesh_name, const std::string& units);

}  // namespace facerig
