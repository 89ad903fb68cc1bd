#pragma once
// Mending a deformation that turns triangles over: the triangles' corners
// are moved, a few at a time, until each faces the way it did at rest.
#include <functional>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

struct UntangleOptions {
  // A triangle is mended once its area, projected onto its plane at rest,
  // is at least this share of its rest area: a little more than none, so
  // that the next change nearby does not turn it over again.
  double least_area = 0.05;
  // Sweeps over the triangles; each mends every turned-over one a step.
  int rounds = 200;
};

// Moves the `movable` corners of the triangles `triangles` (rows of vertex
// indices into `rest` and `x`) at x that face the other way than at rest,
// or nearly, until none does or the rounds run out, and returns how many
// still do. Each sweep projects every such triangle onto "projected area =
// least_area * rest area" (a Kaczmarz step: the smallest move of its
// movable corners that does it, to first order, shared by their gradients),
// and `constrain(vertex, proposed)` returns where the vertex may go instead
// (its own limits: a line it must stay on, a sphere it must not enter).
// Triangles degenerate at rest are left alone. Deterministic: triangles are
// taken in the order given.
int untangle_triangles(Points& x, const Points& rest, const std::vector<Eigen::Vector3i>& triangles,
                       const std::vector<char>& movable, const std::function<Vec3(int, const Vec3&)>& constrain,
                       const UntangleOptions& options = {});

}  // namespace facerig
