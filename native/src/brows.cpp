// Brows: the dark stroke above each eye. Its ends along its own long axis
// are the brow ends; the one nearer the midline is the inner end.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "facerig/texture_landmarks.hpp"

namespace facerig {
namespace {

struct EyePlace {
  double x, y, top;  // centre and the corners' highest point, frame-local
};

EyePlace eye_place(const SearchContext& s, const Landmarks& g, int side) {
  const auto& in = g[side > 0 ? Landmark::eye_inner_L : Landmark::eye_inner_R];
  const auto& out = g[side > 0 ? Landmark::eye_outer_L : Landmark::eye_outer_R];
  if (in.found && out.found) {
    const Vec3 a = s.frame().local(in.position), b = s.frame().local(out.position);
    return {0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), std::max(a.y(), b.y())};
  }
  const double y = s.options.eye_seed_y * s.unit();
  return {side * s.options.eye_seed_x * s.unit(), y, y};
}

// The member nearest the middle of the stroke's end: at the extreme `end`
// along the axis, across it where the members within |cap| of that end lie
// (cap points inwards). The extreme vertex alone would be a corner of a
// blunt end, not its middle.
int end_of(const SearchContext& s, const std::vector<int>& members, const Eigen::Vector2d& axis, double end,
           double cap) {
  const Eigen::Vector2d across(-axis.y(), axis.x());
  double sum = 0;
  int n = 0;
  for (int v : members) {
    const double d = axis.dot(s.local(v).head<2>()) - end;
    if (d * cap >= 0 && std::abs(d) <= std::abs(cap)) {
      sum += across.dot(s.local(v).head<2>());
      ++n;
    }
  }
  const Eigen::Vector2d target = end * axis + (sum / std::max(n, 1)) * across;
  int best = members.front();
  for (int v : members)
    if ((s.local(v).head<2>() - target).squaredNorm() < (s.local(best).head<2>() - target).squaredNorm()) best = v;
  return best;
}

}  // namespace

void find_brows(const TextureContext& ctx, const Landmarks& geometric, Landmarks& out) {
  const SearchContext& s = ctx.search;
  const auto& o = ctx.options;
  for (int side : {+1, -1}) {
    const Landmark inner = side > 0 ? Landmark::brow_inner_L : Landmark::brow_inner_R;
    const Landmark outer = side > 0 ? Landmark::brow_outer_L : Landmark::brow_outer_R;
    const EyePlace eye = eye_place(s, geometric, side);
    const int seed = place_seed(s, eye.x, eye.y + o.brow_rise * s.unit(), s.analysis.front);
    // Above the eye (lashes and the lid crease are dark too) and on its own
    // side (joined brows would make one stroke of both).
    const double floor = eye.top + o.brow_clearance * s.unit();
    const ColourSearch cs = search_colour(ctx, seed, {ColourClass::brows, o.brow_radius, static_cast<int>(o.brow_open_rings)}, [&](int v) {
      const Vec3 l = s.local(v);
      return side * l.x() > 0 && l.y() > floor;
    });
    if (cs.clusters.empty()) {
      out[inner] = out[outer] = missing("no brow-coloured stroke found above the eye");
      continue;
    }
    // A stroke of hairs often breaks where they thin: its pieces lie along
    // one line, as an eye opening's do.
    Cluster brow;
    brow.members = widest_slit(s, cs.region, cs.clusters);
    trace(s, side > 0 ? "brow_L" : "brow_R", cs.region, cs.candidates, brow.members);
    // The stroke's long axis in the front view.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int v : brow.members) mean += s.local(v).head<2>();
    mean /= double(brow.members.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (int v : brow.members) {
      const Eigen::Vector2d d = s.local(v).head<2>() - mean;
      scatter += d * d.transpose();
    }
    const Eigen::Vector2d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvectors().col(1);
    auto along = [&](int v) { return axis.dot(s.local(v).head<2>()); };
    double first = 1e300, last = -1e300;
    for (int v : brow.members) {
      first = std::min(first, along(v));
      last = std::max(last, along(v));
    }
    int lo = end_of(s, brow.members, axis, first, +o.end_cap * s.unit());
    int hi = end_of(s, brow.members, axis, last, -o.end_cap * s.unit());
    if (std::abs(s.local(lo).x()) > std::abs(s.local(hi).x())) std::swap(lo, hi);
    const double confidence = ctx.colour.mean_posterior(brow.members, ColourClass::brows);
    std::vector<char> set(s.analysis.topology.vertex_count(), 0);
    for (int v : brow.members) set[v] = 1;
    out[inner] = border_point(ctx, cs, set, lo, confidence);
    out[outer] = border_point(ctx, cs, set, hi, confidence);
  }
}

}  // namespace facerig
