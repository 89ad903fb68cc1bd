#pragma once
// Agglomerative clustering of candidate vertices (paper section 2.2).
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

struct Cluster {
  std::vector<int> members;  // vertex indices
  Vec3 centroid = Vec3::Zero();
};

// Single-linkage groups: points joined by chains of steps no longer than
// `distance` share a group. Returns a group id per point, 0 .. count-1 in
// order of each group's first point. Linear in the points for any density:
// a grid of cells small enough that a cell's points all lie within
// `distance` of each other joins those at once, and two nearby cells are
// compared point by point only while they are still in different groups.
std::vector<int> link_within(const std::vector<Vec3>& points, double distance);

// Starts with every candidate as its own set and merges sets whose centroids
// are closer than merge_distance, recomputing centroids, until the number of
// sets stops changing. Returns the sets, largest first (ties: lower first
// vertex first, so the result is deterministic). A round is link_within over
// the centroids: O(N) instead of the paper's O(N^2).
std::vector<Cluster> cluster_candidates(const Points& positions, const std::vector<int>& candidates,
                                        double merge_distance);

// The member nearest the cluster's centroid: the paper's feature vertex.
int member_nearest_centroid(const Points& positions, const Cluster& cluster);

}  // namespace facerig
