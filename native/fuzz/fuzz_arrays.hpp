#pragma once
// The raw arrays a caller hands the core (what the bindings build from numpy),
// decoded from fuzz bytes; and the encoder that writes the seed corpus in the
// same layout (make_corpus.cpp). One layout for fuzz_detect and fuzz_rig.
//
// Why a layout and not FuzzedDataProvider: a mutation of one byte should
// change one coordinate or one index, not shift everything after it, and the
// seeds (a ball, a head-like mesh) must be writable from plain arrays.
//
// Little-endian; bytes past the end read as 0.
//   mesh:
//     u8  flags    bit 0: coordinates are raw f64 (NaN, inf, 1e300 ...), else
//                  int16 multiples of a step; bit 1: vertex colours follow;
//                  bits 4-7: e, the step is 10^(e - 8) (1e-8 .. 1e7: tiny and huge heads)
//     u16 V, u16 T  (clamped to kMaxVertices / kMaxTriangles and to the bytes left)
//     V x 3 coordinates, T x 3 u16 vertex indices (each modulo V + 1, so
//     "one past the end" still occurs), V x 3 u8 colours (/ 255) when flagged
//   detect options (fuzz_detect), after the mesh:
//     u8  flags    bit 0: up hint, bit 1: front hint, bit 2: refine_pitch off
//     3 x int8 up, 3 x int8 front (present either way; a hint may be zero)
//   landmarks and frame (fuzz_rig), after the mesh:
//     21 x { u16 vertex (0xFFFF: missing; else modulo V), 3 x int8 offset in
//            1/512 of the bounding box's diagonal }
//     3 x int8 up, 3 x int8 front (made orthonormal; degenerate: +Y, +Z),
//     u16 nose vertex, u8 width in 1/32 of the diagonal (+ 1/32)
//   pose (fuzz_rig), after those: per muscle int8 contraction / 32,
//     int8 jaw / 64 radians, int8 blink_L / 64, int8 blink_R / 64
#include <cstddef>
#include <cstdint>
#include <string>

#include "facerig/frame.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/face_rig.hpp"
#include "facerig/mesh.hpp"

namespace facerig::fuzz {

// Big enough for a coarse head, small enough that one run takes milliseconds.
constexpr int kMaxVertices = 4000;
constexpr int kMaxTriangles = 8000;

// A cursor over the fuzz input.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t u8();
  uint16_t u16();
  int8_t i8() { return static_cast<int8_t>(u8()); }
  int16_t i16() { return static_cast<int16_t>(u16()); }
  double f64();
  size_t left() const { return size_ - at_; }

 private:
  const uint8_t* data_;
  size_t size_, at_ = 0;
};

Mesh decode_mesh(Bytes& in);
DetectOptions decode_detect_options(Bytes& in);
struct RigInputs {
  Landmarks landmarks;
  HeadFrame frame;
};
RigInputs decode_rig_inputs(Bytes& in, const Mesh& mesh);
Pose decode_pose(Bytes& in, size_t muscles);

// The encoders, for the seeds. encode_mesh quantises to the step 10^(e - 8)
// with the smallest e whose int16 range holds every coordinate.
std::string encode_mesh(const Mesh& mesh, bool colours);
std::string encode_detect_options(const DetectOptions& options);
// Each landmark goes to its nearest vertex plus the offset that best
// reproduces its position; the frame's axes are rounded to int8 directions.
std::string encode_rig_inputs(const RigInputs& inputs, const Mesh& mesh);
std::string encode_pose(const Pose& pose);

}  // namespace facerig::fuzz
