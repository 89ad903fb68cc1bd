#pragma once
// Agglomerative clustering of candidate vertices (paper section 2.2).
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

struct Cluster {
  std::vector<int> members;  // vertex indices
  Vec3 centroid = Vec3::Zero();
};

// Starts with every candidate as its own set and merges sets whose centroids
// are closer than merge_distance, recomputing centroids, until the number of
// sets stops changing. Returns the sets, largest first (ties: lower first
// vertex first, so the result is deterministic). Centroids are looked up in a
// grid, so a round costs O(N) instead of the paper's O(N^2).
std::vector<Cluster> cluster_candidates(const Points& positions, const std::vector<int>& candidates,
                                        double merge_distance);

// The member nearest the cluster's centroid: the paper's feature vertex.
int member_nearest_centroid(const Points& positions, const Cluster& cluster);

}  // namespace facerig
