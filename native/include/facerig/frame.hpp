#pragma once
// The head frame (paper section 2.1, first paragraph): which way is up and
// front, how big the head is, where the nose tip is, which part is the skin.
#include <optional>
#include <string>
#include <vector>

#include "facerig/geometry.hpp"
#include "facerig/mesh.hpp"
#include "facerig/topology.hpp"

namespace facerig {

struct FrameOptions {
  std::optional<Vec3> up_hint;     // overrides the detected up (need not be unit)
  std::optional<Vec3> front_hint;  // overrides the detected front
};

struct HeadFrame {
  Vec3 left = Vec3::UnitX(), up = Vec3::UnitY(), front = Vec3::UnitZ();  // orthonormal, left = up x front
  Vec3 nose = Vec3::Zero();  // the nose tip: origin of the frame
  int nose_vertex = -1;
  double width = 0;            // head width (ear to ear) at the nose tip's height: the unit of the search
  double height = 0, depth = 0; // skin extents along up and front
  double symmetry_error = 0;                // mirror misfit / RMS radius (0 = perfectly symmetric)
  double nose_prominence = 0;               // how far the nose stands out / RMS radius (a sphere: ~0.01)
  std::string up_from, front_from;          // "hint" or "detected"

  // Coordinates of p in the frame: (left, up, front) offsets from the nose tip.
  Vec3 local(const Vec3& p) const { return {left.dot(p - nose), up.dot(p - nose), front.dot(p - nose)}; }
  Vec3 world(const Vec3& l) const { return nose + l.x() * left + l.y() * up + l.z() * front; }
};

// Vertices of the largest connected part by area: the skin. Eyeballs, teeth,
// tongue and lashes are usually separate parts and so are left out.
std::vector<char> largest_part_mask(const Mesh& mesh, const Topology& topo);

// The skin and its frame: the largest part when it has a face; else the
// next largest parts (down to a twentieth of its area, four at most) are
// tried in turn, so a head that comes with a larger body, clothes or a
// ground plane as separate parts is still found. Throws the largest part's
// InputError when none has a face.
struct Skin {
  std::vector<char> mask;
  HeadFrame frame;
};
Skin detect_skin_and_frame(const Mesh& mesh, const Topology& topo, const FrameOptions& options);

// The skin a frame was found on: the part holding the vertex nearest its
// nose tip (what build_face_rig and a rig read back use, so that they work
// on the part detection chose).
std::vector<char> skin_of_frame(const Mesh& mesh, const Topology& topo, const HeadFrame& frame);

// Left is the normal of the skin's mirror plane (fixing roll and yaw). The
// nose is the point that stands out most along some direction in that plane;
// front is then the mean normal of the face around it (steadier than the
// nose's own axis), up's sign comes from the shape of the head (the cranium
// is wider than the jaw) with the usual +Y / +Z up conventions as a weak
// prior, and the nose tip is the most forward vertex near the nose. Hints
// replace what they name. Throws InputError when the skin is too small to
// have a frame or nothing stands out like a nose (a ball, a cube).
HeadFrame detect_frame(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                       const FrameOptions& options);

// The same frame turned about its left axis by `pitch` radians (a positive
// angle turns front towards up) with the nose tip re-found as the most
// forward skin vertex near the old one; used once the eyes and mouth are known.
HeadFrame pitch_frame(const HeadFrame& frame, double pitch, const Mesh& mesh, const std::vector<char>& skin);

}  // namespace facerig
