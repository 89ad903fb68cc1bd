#pragma once
// An exactly mirrored head gets an exactly mirrored rig. Modelled heads
// (base meshes, ICT's neutral) are symmetric to the last digit while the
// detector finds each side's landmarks on its own, a few millimetres apart;
// a rig placed from those would smile lopsided on a symmetric face.
#include <string>
#include <vector>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"

namespace facerig {

struct ExactMirror {
  bool found = false;
  Vec3 point = Vec3::Zero(), normal = Vec3::UnitX();  // the mirror plane (normal: the frame's left)
  double misfit = 0;  // median distance from a mirrored skin vertex to the nearest skin vertex, in median edges
};

// p's mirror image across the plane (its normal unit, as exact_mirror gives it).
Vec3 reflect(const Vec3& p, const ExactMirror& m);

// The skin's mirror plane refined from the frame's by pairing mirrored
// vertices with their nearest neighbours; found when the median misfit is
// under `tolerance` median edges (a scan's is near one edge, a mirrored
// model's near zero).
// edge: the skin's median edge length (median_edge_length).
ExactMirror exact_mirror(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin,
                         const HeadFrame& frame, double edge, double tolerance = 0.05);

// Each left/right pair replaced by the mean of itself and its partner's
// mirror image (a missing partner by the mirror image of the one found),
// midline points moved onto the plane. Vertex indices are kept.
Landmarks mirror_averaged(const Landmarks& landmarks, const ExactMirror& mirror);

// An eye whose corners are missing, or lie closer together than
// kLeastEyeWidth of the head's width, takes the mirror image (across the frame's
// mid-plane) of the other eye's corners, with a note in `notes`. Both eyes
// so: the landmarks as they are. Why: the muscles round the eye and the
// lids are placed from both of its corners, and a coarse head (ICT 7006
// decimated to a seventh) had one eye's found on one vertex: no rig at all.
Landmarks with_eye_corners(const Landmarks& landmarks, const HeadFrame& frame, std::vector<std::string>& notes);

// The frame with its left axis the mirror plane's normal and its nose tip on
// the plane (up and front turned the least to stay orthonormal), so that
// offsets to either side are mirror images.
HeadFrame mirrored_frame(const HeadFrame& frame, const ExactMirror& mirror);

}  // namespace facerig
