#pragma once
// Ring-by-ring neighbourhood growth from a seed (paper section 2.1, fig. 2).
#include <vector>

#include "facerig/mesh.hpp"
#include "facerig/topology.hpp"

namespace facerig {

struct GrownRegion {
  std::vector<int> vertices;  // representatives reached, in the order of growth
  std::vector<int> ring;      // ring number of each (seed = 0)
};

// Grows from seed over one-ring edges, one ring per round, keeping vertices
// within `radius` (straight-line distance from the seed) for which
// allowed[v] != 0 (all vertices when allowed is null). Growth stops at
// vertices outside the radius, so the region is the connected patch around
// the seed, never a disjoint piece that merely lies nearby.
GrownRegion grow_region(const Mesh& mesh, const Topology& topo, int seed, double radius,
                        const std::vector<char>* allowed = nullptr);

}  // namespace facerig
