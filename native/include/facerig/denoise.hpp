#pragma once
// Scan noise: how much of a surface's bending is noise, and the surface
// smoothed for the detector when most of it is. The fold and curvature
// tests measure bending per edge, so noise of a fraction of an edge
// (a scan's, or vertex jitter) makes every vertex of a dense region look
// like a fold: ICT heads with noise of a fifth of an edge had their outer
// eye corners pulled 8-18 % IOD out along the temple.
#include "facerig/mesh.hpp"
#include "facerig/topology.hpp"

namespace facerig {

// When a surface counts as noisy (bending_correlation below noisy_below)
// and how many of Taubin's rounds smooth it then (denoise_rounds; below
// very_noisy_below denoise_rounds_strong). Every clean head measured lies
// at 0.71 or more; on ICT, the scan and the sample head with noise of a
// twentieth of an edge (0.47-0.52) 10 rounds did best of 10, 20 and 30
// (landmark mean 3.10 -> 2.76 % IOD), with noise of a fifth (-0.17-0.56)
// 20 did (3.69 -> 3.18). Not at all: noisy_below = -1. (Doubles: the
// detector sets its options by name, as numbers.)
struct NoiseOptions {
  double noisy_below = 0.65, very_noisy_below = 0.3, denoise_rounds = 10, denoise_rounds_strong = 20;
};

// How many rounds of smoothing a surface whose bending_correlation is
// `bending` gets: 0 for a clean one.
int smoothing_rounds(double bending, const NoiseOptions& options);

// How alike neighbouring vertices bend, in [-1, 1]: the correlation, over
// the welded vertices with neighbours, of each vertex's offset from the mean
// of its one-ring along its normal (over its mean edge length, so that
// neither scale nor density counts) with the mean of its neighbours' offsets.
// A smooth surface bends alike locally however coarse its triangles (0.71-0.89
// on every clean head measured: scans, film heads, a 468-vertex mask,
// decimated heads); noise bends each vertex its own way (ICT with Gaussian
// noise of a twentieth of an edge: 0.50, of a fifth: -0.03). A mesh
// subdivided flat reads as noisy too (the scan split 1-to-9 or 1-to-4:
// 0.48-0.58; its new vertices lie flat between old ones that bend), and so
// does an icosahedral sphere of a few levels (all its variation is its
// twelve five-valent vertices). 1 when the bending is the same everywhere
// or fewer than three vertices have neighbours.
// normals: the unit vertex normals (SurfaceFields::normals).
double bending_correlation(const Mesh& mesh, const Topology& topo, const Points& normals);

// The vertices after `rounds` rounds of Taubin's smoothing (a step of 0.5
// towards the one-ring's mean, then one of -0.53 away: low-pass without the
// shrinking plain averaging gives) over the welded one-rings. Copies of a
// position move alike; vertices without neighbours stay. The steps also
// slide vertices along the surface (by up to an edge on irregular
// triangles), which evens out the triangles that noise skewed: moving along
// the normals only, the noisy landmarks' mean got worse, not better (ICT,
// the scan and the sample head with noise of a fifth of an edge: 3.69 ->
// 4.18 % IOD, against 3.20 with full steps). So a vertex of the copy is not
// where the same vertex is on the input: the detector puts its landmarks
// back on the input's nearest vertices.
Points taubin_smoothed(const Mesh& mesh, const Topology& topo, int rounds);

}  // namespace facerig
