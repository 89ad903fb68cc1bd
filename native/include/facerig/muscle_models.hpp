#pragma once
// Waters' (1987) muscle models: how one muscle moves the skin. Pure
// geometry, no landmarks: the rig (a later stage) places the muscles.
//
// Every model here is linear in its contraction c (0 = relaxed, 1 = full):
// the displacement of vertex p is c * d(p), with d fixed by the muscle and
// the rest pose. So a muscle is stored as its sparse field d (the vertices it
// reaches and how far each moves at full contraction), which is exactly a
// shape key, and any mix of contractions is a sparse sum.
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "facerig/mesh.hpp"

namespace facerig {

// A linear muscle (Waters' vector muscle). It pulls skin towards its bony
// attachment V1 (origin) along the line to each vertex; only vertices inside
// the cone of half-angle `zone_angle` around V1->V2 (V2: insertion in the
// skin) and closer to V1 than `falloff_end` move.
//   D = |p - V1|, mu = angle(V2 - V1, p - V1)
//   A = (1 + cos(pi * mu / zone_angle)) / 2                   (angular fall-off)
//   R = cos((1 - D / falloff_start) * pi/2)              for D < Rs
//     = (1 + cos(pi * (D - Rs) / (falloff_end - Rs))) / 2  for Rs <= D < Rf
//   d(p) = strength * |V2 - V1| * A * R * (V1 - p) / D
// Both outer fall-offs are raised cosines, not Waters' cos(mu) (which does
// not reach zero at the cone's edge: a seam) nor the quarter-cosine ramp
// cos(mu / zone * pi/2) (which reaches zero at its steepest: the skin just
// inside slides while the skin just outside stays, and a zygomatic cone drew
// a crease from the nose wing to the ear). A raised cosine meets zero with
// zero slope, so the moved region blends into the still skin.
// `strength` is how far the skin at the fall-off start moves at full
// contraction, as a share of the muscle's length.
// `along_skin` (0 to 1) bends the pull towards the skin's surface: with the
// skin's normal n at p and u = (V1 - p) / D, the skin moves along
// u - along_skin * (u.n) n, normalised, by the same amount. 0 is Waters'
// straight pull. A muscle that slides the skin over the skull (the
// frontalis, whose origin is a sheet over the skull, not a point on it)
// does not pull the forehead into the head along the chord to its origin.
struct LinearMuscle {
  std::string name;
  Vec3 origin = Vec3::Zero(), insertion = Vec3::UnitX();
  double zone_angle = 0.5;   // radians
  double falloff_start = 0;  // Rs, distance from the origin
  double falloff_end = 0;    // Rf > Rs
  double strength = 0.15;
  double along_skin = 0;
  // A muscle of one lip does not reach across the mouth's slit into the
  // other: when bound_normal is not zero, skin moves only on its side of the
  // plane through bound_point, or less than bound_margin * t^2 behind it,
  // t = min(1, |offset along bound_across (unit)| / bound_half): the lips
  // meet at the corners (t = 1), where both move. Past that plane its
  // motion fades out over `bound_band` (a smoothstep of the distance past
  // it over the band; 0 cuts it off at the plane): inside the mouth the
  // lip's lining runs along the plane, and a scan's noise put its vertices
  // on either side of it, moving whole or not at all. (Fading in on its own
  // side instead left a lip's centre found just beside the plane still.)
  Vec3 bound_point = Vec3::Zero(), bound_normal = Vec3::Zero(), bound_across = Vec3::UnitX();
  double bound_half = 1, bound_margin = 0, bound_band = 0;
};

// A sphincter (Waters' elliptic muscle): skin inside the ellipse with centre
// C, semi-axes lx along `axis_x` and ly along `axis_y` (both unit, in the
// muscle's plane) and within `depth` of that plane is drawn towards the
// centre in the plane:
//   x, y = offsets along the axes, h = offset along the plane's normal,
//   r = sqrt(x^2/lx^2 + y^2/ly^2) < 1, |h| < depth
//   d(p) = strength * (1 - r) * -(x axis_x + y axis_y) * (1 - (h/depth)^2)^2
// At full contraction a vertex in the plane moves `strength` of the way to
// the centre, less towards the rim; r = 1 does not move. The depth fades
// the field to zero with zero slope (cut off there, the skin just inside
// would slide while the skin just outside stays: a seam).
// `protrusion` (a length, >= 0) pushes the skin out of the plane as well,
// along `forward` (unit): the lips pursed forwards (a pucker), which a pull
// in the plane cannot do (squeezed, the lips' tissue bulges forwards):
//   d(p) += protrusion * (1 - r^2)^2 * (1 - (h/depth)^2)^2 * forward
// the centre moving by `protrusion`, the push meeting zero at the rim with
// zero slope too.
struct SphincterMuscle {
  std::string name;
  Vec3 centre = Vec3::Zero(), axis_x = Vec3::UnitX(), axis_y = Vec3::UnitY();
  double lx = 1, ly = 1;
  double depth = 1;
  double strength = 0.3;
  double protrusion = 0;
  Vec3 forward = Vec3::Zero();
};

// The vertices a muscle reaches and each one's displacement at full
// contraction.
struct MuscleField {
  std::string name;
  std::vector<int> vertices;
  std::vector<Vec3> displacement;  // one per vertex
};

// The fields over the given vertices (`allowed`, when given, limits them: the
// skin, not the teeth). `skin_normal(v)` is the skin's unit normal at vertex
// v (zero where the surface has none), needed when the muscle's along_skin
// is above 0 and asked for only at the vertices the muscle moves. Throws
// InputError for a muscle without length, with falloff_end <=
// falloff_start, with along_skin outside [0, 1], or with along_skin above 0
// and no skin_normal.
// `runs` (vertex_runs(rest)), when given, lets it skip the runs of vertices
// out of its reach; the field is the same.
struct VertexRuns;
using SkinNormal = std::function<Vec3(int)>;
MuscleField linear_field(const LinearMuscle& m, const Points& rest, const std::vector<char>* allowed = nullptr,
                         const SkinNormal& skin_normal = nullptr, const VertexRuns* runs = nullptr);

// The vertices in runs of kLength consecutive indices, each run's bounding
// box. Meshes list neighbouring vertices near each other (scans, sculpts,
// ICT's model), so most runs are compact and a muscle, which reaches a
// small part of the head, skips most of them (33 muscles looking at every
// vertex were a tenth of the scan's rig build).
struct VertexRuns {
  static constexpr Eigen::Index kLength = 64;
  std::vector<Vec3> low, high;  // by run
  // The squared distance from p to the run's box (0 inside; the meshes the
  // rig takes have finite vertices: validate in mesh.hpp).
  double distance2(size_t run, const Vec3& p) const {
    return (low[run] - p).cwiseMax(p - high[run]).cwiseMax(0.0).squaredNorm();
  }
};
VertexRuns vertex_runs(const Points& rest);
// f(v) for each vertex v of rest in index order, but for the runs (runs:
// vertex_runs(rest); null for none) whose box lies at least sqrt(reach2)
// from p, skipped whole.
template <class F>
void for_each_unskipped(const Points& rest, const VertexRuns* runs, const Vec3& p, double reach2, F&& f) {
  for (Eigen::Index first = 0; first < rest.rows(); first += VertexRuns::kLength) {
    if (runs && runs->distance2(static_cast<size_t>(first / VertexRuns::kLength), p) >= reach2) continue;
    const Eigen::Index end = std::min(rest.rows(), first + VertexRuns::kLength);
    for (Eigen::Index v = first; v < end; ++v) f(v);
  }
}
MuscleField sphincter_field(const SphincterMuscle& m, const Points& rest, const std::vector<char>* allowed = nullptr);

// rest + sum_k contractions[k] * fields[k] (contractions: one per field, any
// real number; 0 leaves the field out). Deterministic: fields are added in order.
Points apply_fields(const Points& rest, const std::vector<MuscleField>& fields, const std::vector<double>& contractions);

// The same in place on positions that may be posed already; contractions
// past the last field, or fields past the last contraction, are left out.
// Throws InputError on a contraction that is not finite.
void add_fields(Points& positions, const std::vector<MuscleField>& fields, const std::vector<double>& contractions);

}  // namespace facerig
