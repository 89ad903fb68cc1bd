#pragma once
// The jaw (paper section 3.3): a rotation about the axis through both jaw
// hinges, acting on the skin below the mouth and the chin with weights that
// grow from the hinges to the lower lip, and on the lower teeth, gums and
// tongue rigidly.
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "facerig/landmarks.hpp"

namespace facerig {

struct JawOptions {
  // The skin is cut by the plane through both hinges and the middle of the
  // mouth slit, and by the plane through the hinges facing front (the neck
  // behind them stays); the weight blends in over this band (in head widths,
  // at least one of the skin's edges) on the jaw's side, so fused lips
  // stretch instead of tearing.
  double blend_band = 0.005;
  // Below the mandible's lower border the weight fades to nothing over this
  // band (head widths), centred on the border, at the jaw's angles: the
  // skin there stretches, the neck behind them stays (ICT 7100's neck moved
  // with anything wider).
  double neck_band = 0.20;
  // Under the chin the band widens to throat_band, its middle sunk by
  // throat_drop below the border (head widths), blending back to neck_band
  // at the angles. There the turn drives the chin's underside into the
  // throat: a band as narrow as at the angles turned skin over from about
  // 25 degrees (266 triangles on 24 heads at 25, 857 at 30; now 5 and 44,
  // most of those inside the mouth). ICT's artist-made jawOpen also moves
  // the throat this far down: 5 % IOD at 0.45-0.5 W below the mouth, under
  // 0.1 % only from 0.75 W. The band's top stays under the chin's front,
  // which turns rigidly.
  double throat_band = 0.45;
  double throat_drop = 0.12;
  // Where opening the jaw by up to unfold_angle (radians; checked in
  // unfold_steps even steps) turns a triangle over, the weights are evened
  // out round it, for up to unfold_rounds rounds (even_out_jaw_folds). The
  // presets open up to 15 degrees, ARKit's jawOpen 20. Steps of 2.5
  // degrees: a sliver may turn over at small angles only (ICT 7208's inside
  // the mouth corner at 4-5, in fear and viseme U, not at 8.3 or more, the
  // steps there were). ICT 7216's lip slivers (a short edge whose two ends'
  // weights differ by 0.01) took 22 rounds; with 20 two of them turned over
  // in every preset that opens the jaw (40: about twice that).
  double unfold_angle = 25 * M_PI / 180;
  int unfold_steps = 10;
  int unfold_rounds = 40;
};

struct JawRig {
  Vec3 hinge_L = Vec3::Zero(), hinge_R = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();            // unit, from hinge_R to hinge_L
  Vec3 cut_normal = Vec3::UnitY();      // unit normal of the cut plane, pointing away from the jaw
  std::vector<int> vertices;            // the vertices the jaw moves
  std::vector<double> weights;          // one each, in (0, 1]
  std::vector<std::string> estimated;   // landmarks that had to be estimated, and how
};

// Paper 3.3: for a skin vertex F on the jaw's side of the cut, with M the
// nearer hinge and Mc the lower lip's centre, w = |M F| / |M Mc| clipped to
// [0, 1] (the two hinges' ratios blended over a mouth width across the
// midline, so the weight has no seam there), times the blend across the cut. Small separate parts (teeth)
// whose centre lies on the jaw's side follow rigidly (w = 1), the others
// (upper teeth, eyeballs) do not move; larger parts (gums and tongue in one
// piece) are cut like the skin.
// Missing hinges are estimated below the ear roots, or from the head's
// proportions. Throws InputError when the mouth corners are missing.
// skin_edge: the skin's median edge length (median_edge_length), worked out
// here when not given (negative).
JawRig build_jaw(const Mesh& mesh, const Topology& topo, const std::vector<char>& skin, const Landmarks& landmarks,
                 const HeadFrame& frame, const JawOptions& options = {}, double skin_edge = -1);

// Where opening the jaw by any of `steps` even steps up to `most_angle`
// (radians) turns a triangle of `mesh` over, its corners take their mean
// weight (a vertex in several such triangles the mean of what they ask: it
// turns as one piece); again, until
// none turns over or `rounds` run out, keeping the round with the fewest.
// Each round evens out one more ring round a fold. Copies welded by `topo`
// share one weight. Only the triangles the jaw reaches at first are looked
// at (a still corner of one may take some weight; its other triangles are
// not). Returns how many triangles still turn over.
// Why: inside the mouth corners ICT's skin has slivers (0.004-0.07 high for
// 1 long; 7301, 7405, 7704, 7806): any weight that varies along one turns it
// over. Evening out a sliver's corners once only moved the fold to its
// neighbours; ring by ring, the neighbours even out too.
int even_out_jaw_folds(JawRig& jaw, const Mesh& mesh, const Topology& topo, double most_angle, int steps,
                       int rounds);

// The jaw opened by one angle (radians), each vertex's turn worked out
// once: where the same opening is applied to many positions (the muscles
// unfolded with the jaw after them), the sines and cosines took 6 % of
// building ICT's rig, turned one by one.
class JawTurn {
 public:
  JawTurn(const JawRig& jaw, int vertex_count, double angle);
  // Where vertex v at p ends up.
  Vec3 operator()(int v, const Vec3& p) const {
    const int k = slot_[static_cast<size_t>(v)];
    return k < 0 ? p : Vec3(hinge_ + turn_[static_cast<size_t>(k)] * (p - hinge_));
  }

 private:
  Vec3 hinge_;
  std::vector<int> slot_;  // by vertex: its turn, -1 off the jaw
  std::vector<Eigen::Matrix3d> turn_;
};

// The rest positions with the jaw opened by `angle` radians (positive opens:
// the chin goes down and back), each vertex turned by weight * angle about the axis.
Points pose_jaw(const Points& rest, const JawRig& jaw, double angle);
// The same in place, on vertices that may already be posed otherwise.
void turn_jaw(Points& positions, const JawRig& jaw, double angle);

}  // namespace facerig
