#pragma once
// The middle of a set of values.
#include <vector>

namespace facerig {

// The middle value of v (of the two middle ones, the upper); 0 when v is empty.
// Takes v by value: nth_element reorders it.
double median(std::vector<double> v);

}  // namespace facerig
