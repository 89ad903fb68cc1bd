#include <Eigen/Cholesky>
#include <algorithm>

#include "facerig/morphology.hpp"
#include "facerig/texture_landmarks.hpp"

namespace facerig {
namespace {

// EM settings: a handful of steps converges from the informed start; the
// ridge keeps a component at least 2 % wide (texel noise), and the class
// keeps a 2 % weight even in a region that turns out to have none of it.
constexpr int kSteps = 8;
constexpr double kRidge = 0.02 * 0.02, kMinWeight = 0.02, kClassShare = 0.15;
// The fitted class must lie this far (squared Mahalanobis distance under the
// fitted skin) from the skin, on the side its trained model lies on: else the
// region has no such colour and EM only split the skin's own shades.
constexpr double kDistinct = 9.0;

size_t component_of(const ColourJudge& j, ColourClass c) {
  for (size_t k = 0; k < j.labels.size(); ++k)
    if (j.labels[k] == c) return k;
  return 0;
}

// The head's judge narrowed to skin and `wanted`, refitted to the domain.
ColourJudge local_judge(const ColourJudge& head, const std::vector<int>& domain, ColourClass wanted) {
  const Gaussian3& skin = head.mixture.components[component_of(head, ColourClass::skin)];
  const Gaussian3& model = head.mixture.components[component_of(head, wanted)];
  std::vector<Vec3> samples;
  for (int v : domain)
    if (head.colours.valid[v]) samples.push_back(head.feature(v));
  // Without colours to fit, or when the fit finds no distinct class, the
  // trained model judges as it is.
  const ColourJudge trained{head.colours, head.skin_rgb, {{skin, model}, {0.5, 0.5}}, {ColourClass::skin, wanted},
                            head.margin};
  if (samples.empty()) return trained;
  // Start the class where this region's most class-like colours are (the
  // share kClassShare that the trained model prefers most over the skin), not
  // at the trained mean: a brow on dark skin is far lighter than a brow on
  // pale skin, relative to its skin, and EM from too far away settles on
  // some other shade.
  const GaussianDensity skin_density(skin), model_density(model);
  std::vector<std::pair<double, size_t>> preference;
  for (size_t i = 0; i < samples.size(); ++i)
    preference.emplace_back(model_density.log_density(samples[i]) - skin_density.log_density(samples[i]), i);
  const size_t top = std::max<size_t>(1, static_cast<size_t>(kClassShare * double(samples.size())));
  std::partial_sort(preference.begin(), preference.begin() + static_cast<long>(top), preference.end(),
                    std::greater<>());
  Gaussian3 start = model;
  start.mean.setZero();
  for (size_t k = 0; k < top; ++k) start.mean += samples[preference[k].second];
  start.mean /= double(top);
  Mixture m = fit_mixture(samples, {{skin, start}, {1.0 - kClassShare, kClassShare}, {0, 1}}, kSteps, kRidge,
                          kMinWeight);
  const Vec3 apart = m.components[1].mean - m.components[0].mean;
  const double distance2 = apart.dot(m.components[0].covariance.ldlt().solve(apart));
  if (distance2 < kDistinct || apart.dot(model.mean - skin.mean) <= 0) return trained;
  return {head.colours, head.skin_rgb, std::move(m), {ColourClass::skin, wanted}, head.margin};
}

// Hysteresis, as in edge detection: from the sure vertices, the set spreads
// ring by ring into neighbours the class merely wins (no margin), so the
// faint ends of a feature (a brow's thinning tail, a lip's blurred border)
// stay on, while faint specks elsewhere, touching nothing sure, stay off.
std::vector<char> extend_weak(const Topology& topo, const std::vector<int>& domain, const ColourJudge& judge,
                              ColourClass wanted, std::vector<char> set, int rings) {
  ColourJudge weak = judge;
  weak.margin = 0;
  std::vector<char> candidate(topo.vertex_count(), 0);
  for (int v : domain) candidate[v] = !set[v] && weak.judge(v) == wanted;
  for (int r = 0; r < rings; ++r) {
    std::vector<int> added;
    for (int v : domain) {
      if (!candidate[v]) continue;
      bool touches = false;
      topo.for_each_neighbour(v, [&](int w) { touches |= set[w] != 0; });
      if (touches) added.push_back(v);
    }
    if (added.empty()) break;
    for (int v : added) {
      set[v] = 1;
      candidate[v] = 0;
    }
  }
  return set;
}

}  // namespace

ColourSearch search_colour_in(const TextureContext& ctx, GrownRegion region, const std::vector<int>& domain,
                              const ColourQuery& q) {
  const ColourClass wanted = q.wanted;
  const auto& topo = ctx.search.analysis.topology;
  const ColourJudge judge = local_judge(ctx.colour, domain, wanted);
  ColourSearch s;
  s.region = std::move(region);
  std::vector<char> set(topo.vertex_count(), 0);
  for (int v : domain)
    if (judge.judge(v) == wanted) {
      set[v] = 1;
      s.candidates.push_back(v);
    }
  // Close first: painted strokes and photographed lips break into pieces at
  // texel noise, and opening the pieces would erase them.
  set = close(topo, domain, std::move(set), static_cast<int>(ctx.options.close_rings));
  set = open(topo, domain, std::move(set), q.open_rings);
  set = extend_weak(topo, domain, judge, wanted, std::move(set), static_cast<int>(ctx.options.weak_rings));
  for (int v : domain)
    if (set[v]) s.members.push_back(v);
  s.clusters = cluster_in_region(ctx.search, s.region, s.members);
  s.mixture = judge.mixture;
  s.wanted = wanted;
  return s;
}

LandmarkPoint border_point(const TextureContext& ctx, const ColourSearch& s, const std::vector<char>& set, int v,
                           double confidence) {
  const SearchContext& sc = ctx.search;
  const ColourJudge judge{ctx.colour.colours, ctx.colour.skin_rgb, s.mixture, {ColourClass::skin, s.wanted}, 0.0};
  const double inside = judge.posterior(v, s.wanted);
  const Vec3 p = sc.mesh.vertices.row(v).transpose();
  Vec3 sum = Vec3::Zero();
  int n = 0;
  sc.analysis.topology.for_each_neighbour(v, [&](int w) {
    if (set[w] || !sc.analysis.front[w]) return;
    const double outside = judge.posterior(w, s.wanted);
    const double t = inside > outside ? std::clamp((inside - 0.5) / (inside - outside), 0.0, 1.0) : 0.5;
    const Vec3 q = sc.mesh.vertices.row(w).transpose();
    const Vec3 crossing = p + t * (q - p);
    sum += crossing;
    ++n;
  });
  if (n == 0) return point_at(sc.mesh, v, confidence);
  const Vec3 at = sum / n;
  // The vertex nearest the crossing: v or one of the outside neighbours.
  int nearest = v;
  double nearest_d2 = (p - at).squaredNorm();
  sc.analysis.topology.for_each_neighbour(v, [&](int w) {
    const double d2 = (sc.mesh.vertices.row(w).transpose() - at).squaredNorm();
    if (!set[w] && sc.analysis.front[w] && d2 < nearest_d2) {
      nearest_d2 = d2;
      nearest = w;
    }
  });
  LandmarkPoint out = point_at(sc.mesh, nearest, confidence);
  out.position = at;
  return out;
}

}  // namespace facerig
