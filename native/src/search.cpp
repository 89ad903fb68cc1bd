#include "facerig/search.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <utility>

namespace facerig {

int place_seed(const SearchContext& ctx, double x, double y, const std::vector<char>& allowed) {
  int best = -1;
  double best_score = 1e300;
  const double depth_weight = 0.1;  // a small pull forwards: the face, not a socket behind it
  for (int v = 0; v < static_cast<int>(allowed.size()); ++v) {
    if (!allowed[v]) continue;
    const Vec3 l = ctx.local(v);
    const double d = distance_2d(l.x() - x, l.y() - y) - depth_weight * l.z();
    if (d < best_score) { best_score = d; best = v; }
  }
  return best;
}

GrownRegion search_region(const SearchContext& ctx, int seed, double radius, const std::vector<char>& allowed) {
  return grow_region(ctx.mesh, ctx.analysis.topology, seed, radius * ctx.unit(), &allowed);
}

namespace {

// Paper section 2.1: where the normal turns fast, the sign of the Gaussian
// curvature (angle deficit only, so uneven density does not matter) must
// change around the vertex for it to be a feature and not a smooth bend.
bool gaussian_sign_changes(const SearchContext& ctx, int v) {
  const auto& deficit = ctx.analysis.fields.angle_deficit;
  const double flat = ctx.options.flat_angle;
  bool positive = deficit[v] > flat, negative = deficit[v] < -flat;
  ctx.analysis.topology.for_each_neighbour(v, [&](int j) {
    positive |= deficit[j] > flat;
    negative |= deficit[j] < -flat;
  });
  return positive && negative;
}

}  // namespace

std::vector<int> geometric_candidates(const SearchContext& ctx, const GrownRegion& region, double q,
                                      const std::vector<char>& seen) {
  // The share is of surface area, not of vertices: a mesh that is dense
  // along the eyelids and coarse on the cheeks must not get a different
  // answer than an even one.
  const auto& rate = ctx.analysis.fields.normal_rate;
  const auto& area = ctx.analysis.fields.area;
  std::vector<int> seen_vertices;
  double total = 0;
  for (int v : region.vertices)
    if (seen[v]) {
      seen_vertices.push_back(v);
      total += area[v];
    }
  std::sort(seen_vertices.begin(), seen_vertices.end(), [&](int a, int b) { return rate[a] > rate[b]; });
  std::vector<int> out;
  double covered = 0;
  for (int v : seen_vertices) {
    if (covered >= (1.0 - q) * total) break;
    covered += area[v];
    if (ctx.options.gaussian_sign_test > 0 && !gaussian_sign_changes(ctx, v)) continue;
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double median_edge(const SearchContext& ctx, const GrownRegion& region) {
  const auto& topo = ctx.analysis.topology;
  size_t count = 0;
  for (int v : region.vertices) count += static_cast<size_t>(topo.ring_offsets[v + 1] - topo.ring_offsets[v]);
  std::vector<double> edges;
  edges.reserve(count);
  for (int v : region.vertices)
    topo.for_each_neighbour(v, [&](int j) { edges.push_back((ctx.mesh.vertices.row(v) - ctx.mesh.vertices.row(j)).norm()); });
  return quantile(std::move(edges), 0.5);
}

std::vector<Cluster> cluster_in_region(const SearchContext& ctx, const GrownRegion& region,
                                       const std::vector<int>& candidates) {
  const double merge = std::max(ctx.options.merge_distance * ctx.unit(), 1.5 * median_edge(ctx, region));
  return cluster_candidates(ctx.mesh.vertices, candidates, merge);
}

namespace {

struct Span {
  double lo = 1e300, hi = -1e300;
};

Span span_of(const SearchContext& ctx, const std::vector<int>& members) {
  Span s;
  for (int v : members) {
    s.lo = std::min(s.lo, ctx.local(v).x());
    s.hi = std::max(s.hi, ctx.local(v).x());
  }
  return s;
}

}  // namespace

Eigen::Vector2d fit_line(const SearchContext& ctx, const std::vector<int>& members) {
  Eigen::MatrixXd A(members.size(), 2);
  Eigen::VectorXd y(members.size());
  for (size_t i = 0; i < members.size(); ++i) {
    const Vec3 l = ctx.local(members[i]);
    A.row(i) << 1.0, l.x();
    y[i] = l.y();
  }
  if (members.size() < 3) return {y.mean(), 0.0};
  return A.colPivHouseholderQr().solve(y);
}

namespace {

// The slit's line: fitted once the slit is wider than it is tall, and
// until then level through its mean height (a slit runs across the face; a
// short piece of one, the cluster at an eye's inner corner on a coarse mesh,
// can be taller than wide and its fitted line points anywhere: MediaPipe's
// mask left its outer corner 25 % IOD short).
Eigen::Vector2d slit_line(const SearchContext& ctx, const std::vector<int>& slit, const Span& across) {
  double lo = 1e300, hi = -1e300, mean = 0;
  for (int v : slit) {
    const double y = ctx.local(v).y();
    lo = std::min(lo, y), hi = std::max(hi, y), mean += y;
  }
  if (across.hi - across.lo > hi - lo) return fit_line(ctx, slit);
  return {mean / static_cast<double>(slit.size()), 0.0};
}

}  // namespace

double slit_gap(const SearchContext& ctx, const GrownRegion& region) {
  return std::max(ctx.options.slit_gap * ctx.unit(), ctx.options.slit_gap_edges * median_edge(ctx, region));
}

std::vector<int> widest_slit(const SearchContext& ctx, const GrownRegion& region, const std::vector<Cluster>& clusters) {
  if (clusters.empty()) return {};
  size_t best = 0;
  double best_width = -1;
  for (size_t i = 0; i < clusters.size(); ++i) {
    const Span s = span_of(ctx, clusters[i].members);
    if (s.hi - s.lo > best_width) { best_width = s.hi - s.lo; best = i; }
  }
  return slit_from(ctx, region, clusters, best);
}

std::vector<int> slit_from(const SearchContext& ctx, const GrownRegion& region, const std::vector<Cluster>& clusters,
                           size_t start) {
  std::vector<int> slit = clusters[start].members;
  std::vector<char> used(clusters.size(), 0);
  used[start] = 1;
  const double band = ctx.options.slit_band * ctx.unit();
  const double gap = slit_gap(ctx, region);
  for (bool grew = true; grew;) {
    grew = false;
    const Span s = span_of(ctx, slit);
    const Eigen::Vector2d line = slit_line(ctx, slit, s);
    for (size_t i = 0; i < clusters.size(); ++i) {
      if (used[i]) continue;
      const Span c = span_of(ctx, clusters[i].members);
      if (c.lo > s.hi + gap || c.hi < s.lo - gap) continue;
      // Most of it on the line: a fissure curves down at its ends.
      size_t on_line = 0;
      for (int v : clusters[i].members) {
        const Vec3 l = ctx.local(v);
        on_line += std::abs(l.y() - (line[0] + line[1] * l.x())) < band;
      }
      if (2 * on_line < clusters[i].members.size()) continue;
      slit.insert(slit.end(), clusters[i].members.begin(), clusters[i].members.end());
      used[i] = 1;
      grew = true;
    }
  }
  return slit;
}

FeatureSearch search_front(const SearchContext& ctx, double x, double y, double radius, double quantile) {
  const auto& front = ctx.analysis.front;
  FeatureSearch s;
  const int seed = place_seed(ctx, x * ctx.unit(), y * ctx.unit(), front);
  s.region = search_region(ctx, seed, radius, ctx.analysis.skin);
  s.candidates = geometric_candidates(ctx, s.region, quantile, front);
  s.clusters = cluster_in_region(ctx, s.region, s.candidates);
  return s;
}

void trace(const SearchContext& ctx, const std::string& feature, const GrownRegion& region,
           const std::vector<int>& candidates, const std::vector<int>& chosen) {
  if (ctx.traces) ctx.traces->push_back({feature, region.vertices, candidates, chosen});
}

LandmarkPoint point_at(const Mesh& mesh, int v, double confidence) {
  LandmarkPoint p;
  p.found = true;
  p.vertex = v;
  p.position = mesh.vertices.row(v).transpose();
  p.confidence = std::clamp(confidence, 0.0, 1.0);
  return p;
}

LandmarkPoint missing(const std::string& reason) {
  LandmarkPoint p;
  p.reason = reason;
  return p;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(q * double(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

}  // namespace facerig
