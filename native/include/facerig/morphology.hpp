#pragma once
// Binary morphology on the mesh (paper section 2.3): a vertex set grows or
// shrinks by whole vertex rings, as an image mask does by pixels.
#include <vector>

#include "facerig/topology.hpp"

namespace facerig {

// Sets are masks over the topology's representatives (1 = in the set), and
// only the vertices of `domain` (a list) take part: the search region, so a
// step costs the region's size, not the mesh's. Neighbours outside the
// domain are ignored, so the domain's own border does not erode the set.
//
// erode: keeps the vertices whose every neighbour (in the domain) is in the set.
// dilate: adds the domain vertices with a neighbour in the set.
// Each step is repeated `rings` times.
std::vector<char> erode(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings);
std::vector<char> dilate(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings);
// open = erode then dilate (removes specks and thin spurs);
// close = dilate then erode (fills holes and notches).
std::vector<char> open(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings);
std::vector<char> close(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings);

// The set's contour: its vertices with a neighbour outside the set (in the
// domain or not), in domain order.
std::vector<int> contour(const Topology& topo, const std::vector<int>& domain, const std::vector<char>& set);

}  // namespace facerig
