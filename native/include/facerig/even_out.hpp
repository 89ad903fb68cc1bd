#pragma once
// A value on a mesh's vertices (a jaw weight, a lid's turn, a blink's hold)
// evened out where it turns triangles over.
#include <unordered_map>
#include <utility>
#include <vector>

#include "facerig/mesh.hpp"
#include "facerig/topology.hpp"

namespace facerig {

// Inputs: `values` by representative (topo), `fixed(r)` for the
// representatives that keep theirs, `anchor(r)` for those a triangle's
// other corners follow, and `folded(values)`, the triangles (rows of
// mesh.triangles, repeats allowed: each counts) those values turn over.
// Each round every folded triangle asks its corners for the mean of its
// anchor corners where it has some (and anchors are in force: the first
// `anchored_rounds` rounds), else the mean of all three; each corner not
// fixed (nor, while anchors are in force, an anchor of that triangle)
// takes the mean of what it is asked. Again, until nothing folds or
// `rounds` run out. Returns the values of the round with the fewest folds
// (the given ones when no round did better) and that count.
// Why one piece: the jaw's weights across the mouth's slivers, the lids'
// widening turns and the holds a blink keeps over an expression all fold
// where a value changes too fast between neighbours, and all mend it so,
// ring by ring round the fold.
template <class Fixed, class Anchor, class Folded>
std::pair<std::vector<double>, size_t> even_out_folds(std::vector<double> values, const Mesh& mesh,
                                                      const Topology& topo, Fixed&& fixed, Anchor&& anchor,
                                                      Folded&& folded, int rounds, int anchored_rounds = 0) {
  std::vector<Eigen::Index> folds = folded(values);
  size_t fewest = folds.size();
  std::vector<double> best = values;
  for (int round = 0; round < rounds && !folds.empty(); ++round) {
    const bool anchors = round < anchored_rounds;
    std::unordered_map<int, std::pair<double, int>> asks;  // representative: (sum, count)
    for (Eigen::Index t : folds) {
      int r[3], anchored = 0;
      for (int k = 0; k < 3; ++k) {
        r[k] = topo.representative[mesh.triangles(t, k)];
        anchored += anchors && anchor(r[k]) ? 1 : 0;
      }
      double shared = 0;
      for (int k : r)
        if (!anchored || anchor(k)) shared += values[k];
      shared /= anchored ? anchored : 3;
      for (int k : r)
        if (!fixed(k) && (!anchored || !anchor(k))) {
          auto& a = asks[k];
          a.first += shared;
          ++a.second;
        }
    }
    for (const auto& [k, a] : asks) values[k] = a.first / a.second;
    folds = folded(values);
    if (folds.size() < fewest) fewest = folds.size(), best = values;
  }
  return {std::move(best), fewest};
}

}  // namespace facerig
