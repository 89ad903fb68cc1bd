#pragma once
// A muscle's field made gentle enough that it never turns a triangle over.
#include <functional>
#include <vector>

#include "facerig/mesh.hpp"
#include "facerig/muscle_models.hpp"
#include "facerig/topology.hpp"

namespace facerig {

// Where the field at full contraction (rest + displacement) would turn a
// triangle over, its corners' displacements are averaged with their
// neighbours' (those outside the field count as still and stay so), round
// by round until no triangle it reaches turns over, for up to `rounds`
// rounds; then, where folds are left, up to `rounds` more that also damp
// the corners and the ring round them, up to `rounds` more that damp those
// at the field's edge harder round by round, and up to `rounds` more that
// damp them all harder round by round (to nothing where they must: a dent
// in the field rather than a fold). In the first `rounds` rounds a sliver (a
// triangle under 5 % as high as its longest side is long) that turns over
// is mended by its apex alone instead: the apex's displacement becomes that
// of the point of the long side beneath it, where the side's two ends'
// displacements are interpolated (a field not held; the ends keep theirs).
//
// Why: a narrow cone (levator labii alaeque nasi's 18 degrees) spans one or
// two triangles of a coarse mesh, so a vertex near its axis moves several
// times as far as its neighbour an edge away, and a triangle laid along the
// pull folds (the scan, ICT heads, in disgust). Only vertices near such
// triangles change; the field still reaches only the vertices it reached.
// Each muscle on its own: two that overlap (levator labii and its alaeque
// nasi part) can still fold a triangle between them; unfold_fields mends
// such a group.
//
// Inputs: `field` over the vertices of `mesh` at rest (copies welded by
// `topo` move alike and stay so).
// Returns how many triangles still turn over (0 when it succeeded).
int unfold_field(MuscleField& field, const Mesh& mesh, const Topology& topo, int rounds);

// The same for muscles contracting together: where their summed fields
// would turn a triangle over, each is eased there as above, on its own
// vertices (none spreads, and easing being linear, their sum is eased
// alike), except the first `held`, which stay as they are (then the others
// are damped harder round by round, to nothing where they must).
// Returns how many triangles the sum still turns over: the fewest of any
// round, whose fields it keeps.
//
// Why `held`: easing a fold that the pair makes can fold triangles beside
// it, and chasing those dug into the stronger muscle's field where it
// mattered (ICT 7306: zygomatic major with risorius folded 7 cheek
// triangles; mended, the mouth corner rose 2.5 % IOD in a smile instead of
// 8.6). A field unfolded on its own, held, and the others eased to nothing
// where they must, leaves no fold of the pair's.
int unfold_fields(const std::vector<MuscleField*>& fields, const Mesh& mesh, const Topology& topo, int rounds,
                  size_t held = 0);

// Where the fields move a vertex to p, `then(vertex, p)` is where it ends up
// (the jaw turning after the muscles, as evaluate does); every vertex of a
// triangle the fields reach goes through it, moved or not.
using AfterFields = std::function<Vec3(int, const Vec3&)>;

// The same for the fields contracted by `contractions` (one each) together,
// and then moved by `then` when there is one. A triangle that `then` alone
// turns over (the fields at rest) is not theirs to mend and is left out.
int unfold_fields(const std::vector<MuscleField*>& fields, const std::vector<double>& contractions, const Mesh& mesh,
                  const Topology& topo, int rounds, size_t held = 0, const AfterFields& then = nullptr);

}  // namespace facerig
