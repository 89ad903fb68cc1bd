#include "facerig/region_grow.hpp"

namespace facerig {

GrownRegion grow_region(const Mesh& mesh, const Topology& topo, int seed, double radius,
                        const std::vector<char>* allowed) {
  GrownRegion region;
  if (seed < 0 || seed >= topo.vertex_count()) return region;
  seed = topo.representative[seed];
  const Vec3 centre = mesh.vertices.row(seed);
  const double r2 = radius * radius;
  std::vector<char> seen(static_cast<size_t>(topo.vertex_count()), 0);
  std::vector<int> front{seed}, next;
  seen[seed] = 1;
  for (int ring = 0; !front.empty(); ++ring) {
    for (int v : front) {
      region.vertices.push_back(v);
      region.ring.push_back(ring);
    }
    next.clear();
    for (int v : front)
      topo.for_each_neighbour(v, [&](int j) {
        if (seen[j]) return;
        seen[j] = 1;
        if ((mesh.vertices.row(j).transpose() - centre).squaredNorm() > r2) return;
        if (allowed && !(*allowed)[j]) return;
        next.push_back(j);
      });
    front.swap(next);
  }
  return region;
}

}  // namespace facerig
