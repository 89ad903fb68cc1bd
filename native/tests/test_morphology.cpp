// Erosion, dilation, opening, closing and contours over vertex rings.
#include <gtest/gtest.h>

#include <numeric>

#include "facerig/morphology.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

// A 9 x 9 vertex grid: vertex (i, j) is i + 9 j; inner vertices have 6
// neighbours (the grid's diagonals run from (i, j) to (i + 1, j + 1)).
struct Grid {
  Mesh mesh = flat_grid(9, 1.0);
  Topology topo = build_topology(mesh, 1e-9);
  std::vector<int> all;
  Grid() : all(81) { std::iota(all.begin(), all.end(), 0); }
  static int at(int i, int j) { return i + 9 * j; }
  std::vector<char> set(std::initializer_list<int> vs) const {
    std::vector<char> s(81, 0);
    for (int v : vs) s[v] = 1;
    return s;
  }
  static int count(const std::vector<char>& s) { return std::accumulate(s.begin(), s.end(), 0); }
};

TEST(Morphology, DilateAddsTheRingAndErodeTakesItBack) {
  const Grid g;
  const int c = Grid::at(4, 4);
  const std::vector<char> one = dilate(g.topo, g.all, g.set({c}), 1);
  EXPECT_EQ(Grid::count(one), 7);  // the vertex and its six neighbours
  for (int w : {Grid::at(3, 4), Grid::at(5, 4), Grid::at(4, 3), Grid::at(4, 5), Grid::at(3, 3), Grid::at(5, 5)})
    EXPECT_TRUE(one[w]);
  EXPECT_FALSE(one[Grid::at(5, 3)]);  // across the other diagonal: not a neighbour
  const std::vector<char> back = erode(g.topo, g.all, one, 1);
  EXPECT_EQ(back, g.set({c}));
  EXPECT_EQ(Grid::count(dilate(g.topo, g.all, g.set({c}), 2)), 19);  // two rings of a hexagonal lattice
}

TEST(Morphology, OpeningRemovesASpeckAndClosingFillsAHole) {
  const Grid g;
  // A 5 x 5 block with a speck far from it and a hole in its middle.
  std::vector<char> s(81, 0);
  for (int j = 1; j <= 5; ++j)
    for (int i = 1; i <= 5; ++i) s[Grid::at(i, j)] = 1;
  s[Grid::at(3, 3)] = 0;
  s[Grid::at(7, 7)] = 1;
  const std::vector<char> closed = close(g.topo, g.all, s, 1);
  EXPECT_TRUE(closed[Grid::at(3, 3)]);  // the hole is filled
  const std::vector<char> opened = open(g.topo, g.all, closed, 1);
  EXPECT_FALSE(opened[Grid::at(7, 7)]);  // the speck is gone
  EXPECT_TRUE(opened[Grid::at(3, 3)]);   // the block stays
  EXPECT_TRUE(opened[Grid::at(1, 1)]);
}

TEST(Morphology, TheDomainBorderDoesNotErodeAndNothingGrowsOutsideIt) {
  const Grid g;
  // Domain: the left half (i <= 4). A set filling the whole domain keeps
  // its vertices at the domain's border, and dilation stays inside.
  std::vector<int> left;
  std::vector<char> s(81, 0);
  for (int v = 0; v < 81; ++v)
    if (v % 9 <= 4) {
      left.push_back(v);
      s[v] = 1;
    }
  EXPECT_EQ(erode(g.topo, left, s, 1), s);
  const std::vector<char> grown = dilate(g.topo, left, g.set({Grid::at(4, 4)}), 3);
  for (int v = 0; v < 81; ++v)
    if (v % 9 > 4) EXPECT_FALSE(grown[v]);
}

TEST(Morphology, ContourIsTheSetsEdge) {
  const Grid g;
  std::vector<char> s(81, 0);
  for (int j = 2; j <= 6; ++j)
    for (int i = 2; i <= 6; ++i) s[Grid::at(i, j)] = 1;
  const std::vector<int> edge = contour(g.topo, g.all, s);
  EXPECT_EQ(edge.size(), 16u);  // the 5 x 5 block's rim
  for (int v : edge) {
    const int i = v % 9, j = v / 9;
    EXPECT_TRUE(i == 2 || i == 6 || j == 2 || j == 6) << i << "," << j;
  }
}

}  // namespace
}  // namespace facerig::testing
