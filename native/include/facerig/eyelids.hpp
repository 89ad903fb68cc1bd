#pragma once
// The eyelids: upper and lower lid turn about the eye's centre until their
// rims meet (a blink). Like the jaw (paper 3.3) a rotation with per-vertex
// amounts; unlike a muscle it is not linear in its control, so it is stored
// as a turn per vertex and applied by `blink`.
#include <string>
#include <vector>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/mirror_landmarks.hpp"
#include "facerig/topology.hpp"

namespace facerig {

struct EyelidOptions {
  // Skin farther than (1 + lid_clearance) * R from the eye's centre is the
  // lids' surface; skin nearer lies on the eyeball (conjunctiva, tear line,
  // the occlusion shells film heads weld to the lids) and is not a rim.
  double lid_clearance = 0.02;
  // Skin within lining_reach * R of the centre that faces the eyeball is the
  // socket's lining behind the lids (film heads model it; ICT's lies up to 8 %
  // beyond the eyeball in places) and is not a rim either. Only with an
  // eyeball part: a guessed sphere says nothing about what faces it.
  double lining_reach = 1.1;
  // Where the rims meet, as a share of the opening above the lower rim (the
  // upper lid does most of a blink).
  double meet = 0.1;
  // What lies between the rims closes to this share of the opening, so that
  // nothing collapses to zero area (film heads weld occlusion shells across
  // the opening: squeezed flatter, they fold).
  double squeeze = 0.1;
  // The upper and lower lids' turns fade (raised cosine) to nothing this many
  // radians beyond their rims (the lid crease, the lid-cheek junction).
  double upper_span = 0.9, lower_span = 0.6;
  // Full turn within inner_reach * R of the centre, none beyond outer_reach * R
  // (the brow and cheek bones stay).
  double inner_reach = 1.45, outer_reach = 2.0;
  // The opening is looked for this share of the corner distance beyond each corner.
  double corner_margin = 0.2;
  // Rounds of averaging the turns with the neighbours' (the rims held), so
  // that neighbouring vertices never turn very differently.
  int smoothing = 10;
  // Rounds of stiffening the triangles a full blink still turns over (each
  // round one more ring: ICT's welded shells need dozens; on ICT 7000, 8
  // rounds left 54 triangles turned over where 40 left 34, measured before
  // the rims stopped following the socket's lining).
  int unfold_rounds = 40;
  // Rounds of untangling what still turns over in the closed lid.
  int untangle_rounds = 40;
  // Sweeps of mending, corner by corner, what untangling leaves turned over
  // (`untangle_triangles`; over ICT 7000-7011 and 7100-7107 full blinks
  // turned 519 triangles over before it and 5 after).
  int mend_rounds = 200;
  // Mending leaves the rims no farther apart than this share of the
  // inter-ocular distance (outer eye corners), or than they were before it:
  // a full blink closes to 1 %.
  double mend_gap = 0.0095;
  // A full blink holds back all of the muscles' pull within hold_band * R
  // of a rim (and between the rims), none beyond hold_gone * R, below the
  // lower rim none beyond hold_gone_below * R (blink_over, hold_back).
  double hold_band = 0.5, hold_gone = 1.2, hold_gone_below = 0.7;
  // A blink below 0 opens the eye wider than modelled (ARKit's eyeWide is
  // -0.25); down to -widest the lid's widening turns nothing over (widen).
  double widest = 0.5;
};

// How many blinks between open and closed a lid's way is mended at, evenly
// spaced (every 1/32: the add-on's blink keys, every 1/8 by default, lie on
// knots). Between knots the way is not mended: with 3 knots (every 1/4), 50
// of 192 ICT heads turned 1-5 triangles over somewhere between them
// (blinked by 0.05, 0.1, ... 0.95), with 7 28, with 15 16 (1 triangle at
// the inner eye corner, most at 0.85), with 31 5. 31 cost ICT's rig build
// 45.0 -> 47.5 ms; the scan's moved within the machine's noise (paired
// runs of fresh builds).
constexpr int kPathKnots = 31;
// Rig files that do not say how many knots their lids have were written with this many.
constexpr int kOldPathKnots = 3;

struct Eyelid {
  Vec3 centre = Vec3::Zero();  // the turns' pivot: the eyeball's centre
  Vec3 axis = -Vec3::UnitX();  // unit, the frame's right (-left): a positive turn lifts the front
  double radius = 0;           // the eyeball's
  std::string centre_from;     // "eyeball part" or "estimated from the eye corners"
  std::vector<int> eyeball_parts;  // parts of the mesh that are this eyeball (they never move)
  std::vector<int> vertices;   // the vertices a blink moves
  std::vector<double> turn;    // one each: radians at a full blink (negative: down)
  std::vector<double> stretch; // one each: relative change of the distance from the axis at a full blink
  std::vector<double> slide;   // one each: how far it moves along the axis at a full blink
  // One each: radians per unit of widening (a blink of -a < 0 turns the
  // vertex by -a * widen_turn); empty (older rigs): the full blink's turns.
  std::vector<double> widen_turn;
  // Skin vertices whose way to closed is mended (mend_path), and for each
  // path_knots offsets, at a blink of 1, 2, ... path_knots times
  // 1 / (path_knots + 1) (linear between them, none at 0 and 1):
  // [vertex 0 at the first knot, at the second, ..., vertex 1 ...].
  std::vector<int> path_vertices;
  std::vector<Vec3> path_offsets;
  int path_knots = kPathKnots;
  // Skin vertices (the lid's and round it) and, one each, the share of the
  // muscles' pull on them a full blink holds back (blink_over): 1 on the
  // rims, between them and near them, fading away from them.
  std::vector<int> hold_vertices;
  std::vector<double> hold;
  std::vector<int> upper_rim, lower_rim;  // the rims' vertices, in order along the axis
  std::string note;            // when nothing moves: why (no opening: the eye is modelled closed)
};

struct EyelidRig {
  Eyelid left, right;
};

// Finds each eye's pivot (the fitted sphere of the eyeball part near the eye
// corners when there is one, else estimated from the corners) and its
// opening: in the chart of (position along the axis, angle about it) the
// lids' skin leaves a gap where the eyeball shows (an eye hole, or the
// eyeball behind the lid margins); its edges per column are the rims. Every
// lid vertex turns so that the rims meet at `meet` of the opening, fading
// with its angle beyond its rim and its distance from the centre. An eye
// modelled closed has no gap: its lid gets no vertices and a note. Throws
// InputError when the eye corners are missing. With `mirror` (a skin that is
// its own mirror image across it) the right lid is the mirror image of the
// left (its vertices, turns, stretches and rims), so both close alike.
// Each lid also gets the holds blink_over uses (hold_vertices, hold) and
// the turns a blink below 0 opens it wider by (widen_turn), and its way
// between open and closed is mended where it would fold (path_vertices).
// Closed, a lid goes out from the pivot where the eyeball part would show
// through its triangles (chords: a coarse lid let the cornea through).
// With `finding` (the mesh's vertices smoothed, for a noisy surface:
// denoise.hpp) the opening is found there and the turns are worked out at
// the mesh's own vertices: noise of a twentieth of an edge tips single
// triangles across the lines between lid, eyeball and socket lining (which
// way they face, how far their corners lie from the centre), and the rims
// then ran round the holes it made. ICT 7000-7011 and 7100-7107, the scan,
// the sample head, the mask and MakeHuman, two seeds each: at that noise
// eyes left open (> 1 % IOD) 20 -> 5 of 48 heads, heads folding in a blink
// 5 -> 2; at a fifth of an edge 42 -> 33 and 27 -> 11. Lids built whole on
// the smoothed copy, turns and all, folded 60-195 triangles a blink on ICT.
EyelidRig build_eyelids(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                        const Landmarks& landmarks, const HeadFrame& frame, const EyelidOptions& options = {},
                        const ExactMirror* mirror = nullptr, const Points* finding = nullptr);

// Turns each of the lid's vertices by amount * turn about the axis through
// the centre, scales its distance from the axis by 1 + amount * stretch and
// moves it amount * slide along the axis (amount 1: closed; 0: as
// modelled). The stretch only matches the two rims' distances (a few per
// cent) and never takes lid skin into the eyeball; the slide spreads a rim
// that runs steeply (at the corners) along the line where the rims meet.
// Below 0 the eye opens wider: each vertex only turns, by amount *
// widen_turn (stretch and slide are the closed lid's, and they would take
// it into the eyeball). Between 0 and 1 the path offsets are added.
void blink(Points& positions, const Eyelid& lid, double amount);

// The lid blinked by `amount` over a pose: `positions` is `rest` moved by
// the muscles. Each lid vertex goes where `blink` takes it at rest, plus
// the muscles' pull, less amount * hold of it where it is held, so that a
// full blink closes the lid as it was built whatever the muscles do (the
// brow raisers lift the upper lid by up to 4 % IOD, and the blink turned
// on top of them left it open). Linear in the pull: additive shape keys
// (the muscles', the blink's, and per muscle and eye one corrective key of
// -hold times the muscle's field, driven by the product of the two
// controls) give the same.
void blink_over(Points& positions, const Points& rest, const Eyelid& lid, double amount);
// The share of the muscles' pull on held vertex i (lid.hold_vertices[i])
// that blink_over keeps at `amount`.
inline double pull_kept(const Eyelid& lid, size_t i, double amount) { return 1 - amount * lid.hold[i]; }

// How far from closed the eye is at `positions`: the largest distance between
// the upper and the lower rim (polylines in axis order) at the same place
// along the axis, over the opening less 5 % at each corner. 0 without rims.
double eyelid_gap(const Points& positions, const Eyelid& lid);

}  // namespace facerig
