#pragma once
// The search of paper section 2.1: seeds placed by facial proportion, regions
// grown ring by ring from them, candidate tests on every reached vertex.
// Shared by the feature finders (eye_corners, mouth_corners, nose, ears).
#include <cmath>
#include <vector>

#include "facerig/cluster.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/region_grow.hpp"

namespace facerig {

struct SearchContext {
  const Mesh& mesh;
  const SurfaceAnalysis& analysis;
  const GeometricOptions& options;
  std::vector<SearchTrace>* traces = nullptr;  // optional record of every search

  const HeadFrame& frame() const { return analysis.frame; }
  double unit() const { return analysis.frame.width; }  // every length is a fraction of this
  Vec3 local(int v) const { return analysis.frame.local(mesh.vertices.row(v).transpose()); }
};

// The length of a 2-D offset (frame-local coordinates seen from one side).
// std::hypot guards against overflow no head comes near, at a few per cent
// of a whole detection.
inline double distance_2d(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

// The vertex of `allowed` nearest to frame-local (x, y) as seen from the
// front, preferring the frontmost where several project close together.
int place_seed(const SearchContext& ctx, double x, double y, const std::vector<char>& allowed);

// The region of paper fig. 2 around a seed, limited to `allowed` vertices.
GrownRegion search_region(const SearchContext& ctx, int seed, double radius, const std::vector<char>& allowed);

// The fastest-folding seen vertices of the region, covering the share
// 1 - quantile of its seen surface area: the geometric candidates. Regions
// grow over the whole skin (a fold that hides a strip of skin must not cut
// the region apart) and only the candidates need to be seen.
std::vector<int> geometric_candidates(const SearchContext& ctx, const GrownRegion& region, double quantile,
                                      const std::vector<char>& seen);

// Clusters the candidates with the threshold of GeometricOptions, widened to
// 1.5 edge lengths of the region where the mesh is coarse (otherwise a
// coarse mesh's candidates would never merge).
std::vector<Cluster> cluster_in_region(const SearchContext& ctx, const GrownRegion& region,
                                       const std::vector<int>& candidates);

// The members of the horizontal slit (eye opening, mouth line) among the
// clusters: the cluster spanning the widest range along the left axis, joined
// with the clusters lying along its line (see GeometricOptions::slit_band).
// `region` gives the mesh's resolution there: on a coarse mesh the gap
// allowed between pieces grows to a few of its edges, since a slit's flat
// middle there has no vertex that folds at all.
std::vector<int> widest_slit(const SearchContext& ctx, const GrownRegion& region, const std::vector<Cluster>& clusters);
// The same slit grown from clusters[start] whatever its width.
std::vector<int> slit_from(const SearchContext& ctx, const GrownRegion& region, const std::vector<Cluster>& clusters,
                           size_t start);
// How far apart along the left axis a slit's pieces may lie (see
// GeometricOptions::slit_gap and slit_gap_edges).
double slit_gap(const SearchContext& ctx, const GrownRegion& region);
// Least-squares line y = a + b x through the members (frame-local); the
// level line through their mean height for fewer than 3.
Eigen::Vector2d fit_line(const SearchContext& ctx, const std::vector<int>& members);
// The median edge length of the region's vertices.
double median_edge(const SearchContext& ctx, const GrownRegion& region);

// One front-of-face search (paper fig. 3): the seed at frame-local (x, y)
// (fractions of the unit), the region grown over the skin within `radius`,
// its candidates seen from the front (see geometric_candidates) and their
// clusters, largest first.
struct FeatureSearch {
  GrownRegion region;
  std::vector<int> candidates;
  std::vector<Cluster> clusters;
};
FeatureSearch search_front(const SearchContext& ctx, double x, double y, double radius, double quantile);

// Records a search when the caller asked for traces.
void trace(const SearchContext& ctx, const std::string& feature, const GrownRegion& region,
           const std::vector<int>& candidates, const std::vector<int>& chosen);

// Fills a found landmark at vertex v with the given confidence.
LandmarkPoint point_at(const Mesh& mesh, int v, double confidence);
LandmarkPoint missing(const std::string& reason);

// Value below which a fraction q of `values` lies.
double quantile(std::vector<double> values, double q);

}  // namespace facerig
