// Ear roots and jaw hinges. The outer ear is the patch at the side of the
// head that stands out of the skull's surface: the skull there is fitted as a
// plane to the ring of skin around the ear, and what rises clearly above it is
// the ear. The root is the ear's front edge at mid-ear height (by the
// tragus); the hinge is where the lobe's lower end meets the head. A mesh
// whose sides end in an open rim (a face mask) has no ears to find.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "facerig/features.hpp"

namespace facerig {
namespace {

// The most lateral skin vertex at about nose height, behind the face.
int ear_seed(const SearchContext& ctx, int side) {
  const auto& topo = ctx.analysis.topology;
  int seed = -1;
  for (int v = 0; v < topo.vertex_count(); ++v) {
    if (!ctx.analysis.skin[v] || topo.representative[v] != v) continue;
    const Vec3 l = ctx.local(v);
    if (std::abs(l.y()) > 0.1 * ctx.unit() || l.z() > -0.3 * ctx.unit()) continue;
    if (seed < 0 || side * l.x() > side * ctx.local(seed).x()) seed = v;
  }
  return seed;
}

// Height of each region vertex above the skull: the lateral offset fitted
// (least squares) as a quadratic in height and depth, first to the region's
// outer ring (skull, no ear), then refitted a few times to every vertex
// lying close to the previous fit, so the skull right under the ear shapes
// the fit and the ear and the deep concha do not.
std::vector<double> height_above_skull(const SearchContext& ctx, const GrownRegion& region, int side, double radius) {
  const size_t n = region.vertices.size();
  std::vector<Vec3> local(n);  // read 9 times each: framed once
  for (size_t i = 0; i < n; ++i) local[i] = ctx.local(region.vertices[i]);
  const Vec3 seed = local.front();
  auto terms = [&](const Vec3& l) {
    const double y = (l.y() - seed.y()) / radius, z = (l.z() - seed.z()) / radius;
    return Eigen::Matrix<double, 1, 6>(1.0, y, z, y * y, z * z, y * z);
  };
  std::vector<double> h(n, 0.0);
  std::vector<char> use(n);
  for (size_t i = 0; i < n; ++i) use[i] = (local[i] - seed).norm() > 0.75 * radius;
  const double close = 0.01 * ctx.unit();
  for (int round = 0; round < 4; ++round) {
    const long count = std::count(use.begin(), use.end(), 1);
    if (count < 12) return h;
    // Normal equations: the terms are scaled to the region (order 1), so
    // they are well conditioned, and a dense mesh's region (200k vertices
    // on a million-vertex head) needs no n x 6 matrix.
    Eigen::Matrix<double, 6, 6> AtA = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Atb = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < n; ++i) {
      if (!use[i]) continue;
      const Eigen::Matrix<double, 1, 6> a = terms(local[i]);
      AtA.noalias() += a.transpose() * a;
      Atb += a.transpose() * (side * local[i].x());
    }
    const Eigen::Matrix<double, 6, 1> c = AtA.colPivHouseholderQr().solve(Atb);
    for (size_t i = 0; i < n; ++i) {
      h[i] = side * local[i].x() - terms(local[i]).dot(c);
      use[i] = std::abs(h[i]) < close;
    }
  }
  return h;
}

// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// The most forward x where the closed outline crosses height y.
double front_edge_at(const std::vector<Eigen::Vector2d>& outline, double y) {
  double best = -1e300;
  for (size_t i = 0; i < outline.size(); ++i) {
    const auto& a = outline[i];
    const auto& b = outline[(i + 1) % outline.size()];
    if ((a.y() - y) * (b.y() - y) > 0 || a.y() == b.y()) continue;
    best = std::max(best, a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
  }
  return best;
}

// Of the vertices projecting (side view) within `snap` of `at`, the one
// scoring lowest by `score` (vertex -> value); vertices farther away pay
// their distance, so a sparse mesh still gives an answer.
template <class Score>
int best_near(const SearchContext& ctx, const std::vector<int>& vertices, const Eigen::Vector2d& at, double snap,
              Score score) {
  int best = -1;
  double best_value = 1e300;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Vec3 l = ctx.local(vertices[i]);
    const double d = distance_2d(l.z() - at.x(), l.y() - at.y());
    const double value = score(i) + (d > snap ? 10 * (d - snap) : 0.0);
    if (value < best_value) { best_value = value; best = vertices[i]; }
  }
  return best;
}

}  // namespace

void find_ears(const SearchContext& ctx, Landmarks& out) {
  const auto& o = ctx.options;
  for (int side : {+1, -1}) {
    const Landmark root = side > 0 ? Landmark::ear_root_L : Landmark::ear_root_R;
    const Landmark hinge = side > 0 ? Landmark::jaw_hinge_L : Landmark::jaw_hinge_R;
    const int seed = ear_seed(ctx, side);
    if (seed < 0 || ctx.analysis.topology.boundary[seed] || ctx.local(seed).z() > -0.45 * ctx.unit()) {
      out[root] = out[hinge] = missing("the mesh has no ear on this side (its surface ends before the side of the head)");
      continue;
    }
    const double radius = o.ear_radius * ctx.unit();
    const GrownRegion region = search_region(ctx, seed, o.ear_radius, ctx.analysis.skin);
    const std::vector<double> h = height_above_skull(ctx, region, side, radius);
    // The ear: the connected patch standing out of the skull around the most
    // protruding vertex (what else stands out is a fitting error).
    // The threshold follows the ear's own height, so the skull's bulges
    // beside a large ear do not join it.
    std::vector<char> raised(ctx.analysis.skin.size(), 0);
    const size_t top = static_cast<size_t>(std::max_element(h.begin(), h.end()) - h.begin());
    const double threshold = std::max(o.ear_height * ctx.unit(), o.ear_height_share * h[top]);
    for (size_t i = 0; i < region.vertices.size(); ++i) raised[region.vertices[i]] = h[i] > threshold;
    const GrownRegion patch = grow_region(ctx.mesh, ctx.analysis.topology, region.vertices[top], radius, &raised);
    std::vector<char> in_ear(raised.size(), 0);
    for (int v : patch.vertices) in_ear[v] = 1;
    // Its top is that of what stands out clearly (ear_top_share of the
    // greatest height): the skull behind a large ear can bulge past the
    // threshold and join the patch above the helix (ICT 1002, 1018), while
    // the lobe, which stands out least, still sets the bottom.
    std::vector<int> ear;
    double lo = 1e300, hi = -1e300;
    for (size_t i = 0; i < region.vertices.size(); ++i) {
      const int v = region.vertices[i];
      if (!in_ear[v]) continue;
      ear.push_back(v);
      lo = std::min(lo, ctx.local(v).y());
      if (h[i] >= o.ear_top_share * h[top]) hi = std::max(hi, ctx.local(v).y());
    }
    if (ear.size() < 8 || hi - lo < o.ear_min_length * ctx.unit()) {
      out[root] = out[hinge] = missing("no ear stands out at the side of the head");
      continue;
    }
    trace(ctx, side > 0 ? "ear_L" : "ear_R", region, ear, ear);
    // Seen from the side, the ear's outline (convex hull: it spans the deep
    // concha too) has the root on its front edge at mid-height and the hinge
    // at its lower front end, where the lobe meets the cheek.
    std::vector<Eigen::Vector2d> outline;  // (forward, up)
    for (int v : ear) outline.emplace_back(ctx.local(v).z(), ctx.local(v).y());
    outline = convex_hull(outline);
    const double mid = 0.5 * (lo + hi);
    const Eigen::Vector2d root_at(front_edge_at(outline, mid), mid);
    // The lobe's lower attachment: level with the ear's lowest point, just in
    // front of the ear's front edge, where the jaw's ramus rises.
    const Eigen::Vector2d hinge_at(root_at.x() + o.hinge_forward * ctx.unit(), lo - o.hinge_drop * ctx.unit());
    const double snap = 0.03 * ctx.unit();
    // The root is the surface a viewer of that side sees there (the
    // outermost). The hinge is where the lobe is attached: seen from the
    // side it lies in front of and below the lobe, often outside the region
    // grown from the ear's rim (so all the skin of this side is searched),
    // and of the surfaces there it is the innermost within hinge_depth of
    // the outermost: the crease behind a lobe that hangs free, not the
    // lobe's outer face, and not the mouth's inside further in.
    const auto& rv = region.vertices;
    auto outward = [&](int v) { return side * ctx.local(v).x(); };
    const int r = best_near(ctx, rv, root_at, snap, [&](size_t i) { return -outward(rv[i]); });
    std::vector<int> side_skin;
    side_skin.reserve(static_cast<size_t>(ctx.analysis.topology.vertex_count() / 2));
    for (int v = 0; v < ctx.analysis.topology.vertex_count(); ++v)
      if (ctx.analysis.skin[v] && outward(v) > 0 && ctx.local(v).z() < 0) side_skin.push_back(v);
    const int outer = best_near(ctx, side_skin, hinge_at, snap, [&](size_t i) { return -outward(side_skin[i]); });
    const double deepest = outer < 0 ? 0 : outward(outer) - o.hinge_depth * ctx.unit();
    const int h_v = best_near(ctx, side_skin, hinge_at, snap, [&](size_t i) {
      const double x = outward(side_skin[i]);
      return x < deepest ? 1e9 : x;
    });
    const double confidence = std::min(1.0, (hi - lo) / (0.3 * ctx.unit()));
    out[root] = r < 0 ? missing("the ear's front edge was not found") : point_at(ctx.mesh, r, confidence);
    out[hinge] = h_v < 0 ? missing("the ear lobe's attachment was not found") : point_at(ctx.mesh, h_v, confidence);
  }
}

}  // namespace facerig
