#include "facerig/cluster.hpp"

#include <algorithm>
#include <numeric>

#include "facerig/spatial_grid.hpp"

namespace facerig {
namespace {

int root_of(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

Vec3 centroid_of(const Points& positions, const std::vector<int>& members) {
  Vec3 c = Vec3::Zero();
  for (int v : members) c += positions.row(v).transpose();
  return members.empty() ? c : Vec3(c / double(members.size()));
}

}  // namespace

std::vector<Cluster> cluster_candidates(const Points& positions, const std::vector<int>& candidates,
                                        double merge_distance) {
  std::vector<Cluster> sets;
  sets.reserve(candidates.size());
  for (int v : candidates) sets.push_back({{v}, positions.row(v).transpose()});
  std::vector<int> hits;
  for (size_t previous = sets.size() + 1; sets.size() < previous && sets.size() > 1;) {
    previous = sets.size();
    std::vector<Vec3> centres;
    centres.reserve(sets.size());
    for (const auto& s : sets) centres.push_back(s.centroid);
    const SpatialGrid grid(centres, merge_distance);
    std::vector<int> parent(sets.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (size_t i = 0; i < sets.size(); ++i) {
      grid.within(centres[i], merge_distance, hits);
      for (int j : hits) parent[root_of(parent, static_cast<int>(i))] = root_of(parent, j);
    }
    std::vector<int> slot(sets.size(), -1);
    std::vector<Cluster> merged;
    for (size_t i = 0; i < sets.size(); ++i) {
      const int r = root_of(parent, static_cast<int>(i));
      if (slot[r] < 0) { slot[r] = static_cast<int>(merged.size()); merged.emplace_back(); }
      auto& m = merged[slot[r]].members;
      m.insert(m.end(), sets[i].members.begin(), sets[i].members.end());
    }
    for (auto& m : merged) m.centroid = centroid_of(positions, m.members);
    sets.swap(merged);
  }
  for (auto& s : sets) std::sort(s.members.begin(), s.members.end());
  std::sort(sets.begin(), sets.end(), [](const Cluster& a, const Cluster& b) {
    if (a.members.size() != b.members.size()) return a.members.size() > b.members.size();
    return a.members.front() < b.members.front();
  });
  return sets;
}

int member_nearest_centroid(const Points& positions, const Cluster& cluster) {
  int best = -1;
  double best_d = 0;
  for (int v : cluster.members) {
    const double d = (positions.row(v).transpose() - cluster.centroid).squaredNorm();
    if (best < 0 || d < best_d) { best = v; best_d = d; }
  }
  return best;
}

}  // namespace facerig
