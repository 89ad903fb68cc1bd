#include "facerig/cluster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>
#include <unordered_map>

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

std::vector<int> link_within(const std::vector<Vec3>& points, double distance) {
  const size_t n = points.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto join = [&](int a, int b) { parent[root_of(parent, a)] = root_of(parent, b); };
  if (n > 1 && distance > 0) {
    // A cell's diagonal is `distance` (a hair less, so rounding never joins
    // two points of one cell that are farther apart); points closer than
    // that can then lie up to two cells apart along an axis.
    const double cell = distance / std::sqrt(3.0) * (1 - 1e-9);
    Vec3 lo = points.front();
    for (const Vec3& p : points) lo = lo.cwiseMin(p);
    using Key = std::array<long long, 3>;
    auto key_of = [&](const Vec3& p) {
      return Key{static_cast<long long>((p.x() - lo.x()) / cell), static_cast<long long>((p.y() - lo.y()) / cell),
                 static_cast<long long>((p.z() - lo.z()) / cell)};
    };
    // Points sorted by cell; a cell is a run of that order.
    std::vector<std::pair<Key, int>> keyed(n);
    for (size_t i = 0; i < n; ++i) keyed[i] = {key_of(points[i]), static_cast<int>(i)};
    std::sort(keyed.begin(), keyed.end());
    std::vector<size_t> start;  // runs: cell c holds keyed[start[c] .. start[c+1])
    struct KeyHash {
      size_t operator()(const Key& k) const {
        return static_cast<size_t>((k[0] * 73856093LL) ^ (k[1] * 19349663LL) ^ (k[2] * 83492791LL));
      }
    };
    std::unordered_map<Key, int, KeyHash> cell_index;
    for (size_t i = 0; i < n; ++i)
      if (i == 0 || keyed[i].first != keyed[i - 1].first) {
        cell_index.emplace(keyed[i].first, static_cast<int>(start.size()));
        start.push_back(i);
      }
    start.push_back(n);
    const double d2 = distance * distance;
    for (size_t c = 0; c + 1 < start.size(); ++c) {
      for (size_t i = start[c] + 1; i < start[c + 1]; ++i) join(keyed[i].second, keyed[start[c]].second);
      const Key& k = keyed[start[c]].first;
      // Each pair of cells once: the neighbours after this one in key order,
      // those whose nearest corners are within `distance`.
      for (int dx = -2; dx <= 2; ++dx)
        for (int dy = -2; dy <= 2; ++dy)
          for (int dz = -2; dz <= 2; ++dz) {
            if (std::make_tuple(dx, dy, dz) <= std::make_tuple(0, 0, 0)) continue;
            auto gap = [](int d) { return std::max(std::abs(d) - 1, 0); };
            if ((gap(dx) * gap(dx) + gap(dy) * gap(dy) + gap(dz) * gap(dz)) * cell * cell > d2) continue;
            const auto other = cell_index.find(Key{k[0] + dx, k[1] + dy, k[2] + dz});
            if (other == cell_index.end()) continue;
            const size_t o = static_cast<size_t>(other->second);
            if (root_of(parent, keyed[start[c]].second) == root_of(parent, keyed[start[o]].second)) continue;
            [&] {
              for (size_t i = start[c]; i < start[c + 1]; ++i)
                for (size_t j = start[o]; j < start[o + 1]; ++j)
                  if ((points[keyed[i].second] - points[keyed[j].second]).squaredNorm() <= d2) {
                    join(keyed[i].second, keyed[j].second);
                    return;
                  }
            }();
          }
    }
  }
  std::vector<int> group(n, -1), id(n, -1);
  int count = 0;
  for (size_t i = 0; i < n; ++i) {
    int& r = id[root_of(parent, static_cast<int>(i))];
    if (r < 0) r = count++;
    group[i] = r;
  }
  return group;
}

std::vector<Cluster> cluster_candidates(const Points& positions, const std::vector<int>& candidates,
                                        double merge_distance) {
  std::vector<Cluster> sets;
  sets.reserve(candidates.size());
  for (int v : candidates) sets.push_back({{v}, positions.row(v).transpose()});
  for (size_t previous = sets.size() + 1; sets.size() < previous && sets.size() > 1;) {
    previous = sets.size();
    std::vector<Vec3> centres;
    centres.reserve(sets.size());
    for (const auto& s : sets) centres.push_back(s.centroid);
    const std::vector<int> group = link_within(centres, merge_distance);
    std::vector<Cluster> merged(static_cast<size_t>(*std::max_element(group.begin(), group.end()) + 1));
    for (size_t i = 0; i < sets.size(); ++i) {
      auto& m = merged[static_cast<size_t>(group[i])].members;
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
