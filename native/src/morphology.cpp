#include "facerig/morphology.hpp"

namespace facerig {
namespace {

// Marks the domain in a scratch mask for the duration of a call.
struct DomainMask {
  std::vector<char> in;
  DomainMask(const Topology& topo, const std::vector<int>& domain) : in(topo.vertex_count(), 0) {
    for (int v : domain) in[v] = 1;
  }
};

std::vector<char> step(const Topology& topo, const std::vector<int>& domain, const std::vector<char>& in_domain,
                       const std::vector<char>& set, bool grow) {
  std::vector<char> out = set;
  for (int v : domain) {
    if (set[v] == grow) continue;  // eroding keeps outsiders out, dilating keeps insiders in
    bool flip = false;
    topo.for_each_neighbour(v, [&](int w) { flip |= in_domain[w] && set[w] == grow; });
    if (flip) out[v] = grow;
  }
  return out;
}

std::vector<char> repeat(const Topology& topo, const std::vector<int>& domain, const std::vector<char>& in_domain,
                         std::vector<char> set, int rings, bool grow) {
  for (int i = 0; i < rings; ++i) set = step(topo, domain, in_domain, set, grow);
  return set;
}

}  // namespace

std::vector<char> erode(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings) {
  const DomainMask d(topo, domain);
  return repeat(topo, domain, d.in, std::move(set), rings, false);
}

std::vector<char> dilate(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings) {
  const DomainMask d(topo, domain);
  return repeat(topo, domain, d.in, std::move(set), rings, true);
}

std::vector<char> open(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings) {
  const DomainMask d(topo, domain);
  return repeat(topo, domain, d.in, repeat(topo, domain, d.in, std::move(set), rings, false), rings, true);
}

std::vector<char> close(const Topology& topo, const std::vector<int>& domain, std::vector<char> set, int rings) {
  const DomainMask d(topo, domain);
  return repeat(topo, domain, d.in, repeat(topo, domain, d.in, std::move(set), rings, true), rings, false);
}

std::vector<int> contour(const Topology& topo, const std::vector<int>& domain, const std::vector<char>& set) {
  std::vector<int> out;
  for (int v : domain) {
    if (!set[v]) continue;
    bool edge = false;
    topo.for_each_neighbour(v, [&](int w) { edge |= !set[w]; });
    if (edge) out.push_back(v);
  }
  return out;
}

}  // namespace facerig
