#include "fuzz_arrays.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace facerig::fuzz {
namespace {

constexpr uint16_t kMissing = 0xFFFF;

// 10^(e - 8) for the exponent in a mesh's flag bits 4-7.
double step_of(int e) { return std::pow(10.0, e - 8); }

Vec3 vertex(const Mesh& m, Eigen::Index i) { return m.vertices.row(i).transpose(); }

// The unit of landmark offsets and frame widths: the bounding box's diagonal,
// or 1 when the box has none (one point, or coordinates that overflow it).
double diagonal(const Mesh& m) {
  if (m.vertices.rows() == 0) return 1.0;
  const double d = (m.vertices.colwise().maxCoeff() - m.vertices.colwise().minCoeff()).norm();
  return std::isfinite(d) && d > 0 ? d : 1.0;
}

Vec3 i8_vector(Bytes& in) {
  const double x = in.i8(), y = in.i8(), z = in.i8();
  return {x, y, z};
}

// The frame's axes as detect_frame makes them: orthonormal, left = up x front.
// A zero or parallel pair gives the default +Y up, +Z front.
void set_axes(HeadFrame& f, const Vec3& up, const Vec3& front) {
  const Vec3 u = up.normalized();
  const Vec3 fr = (front - front.dot(u) * u);
  if (up.norm() < 0.5 || fr.norm() < 0.5) return;
  f.up = u;
  f.front = fr.normalized();
  f.left = f.up.cross(f.front);
}

Eigen::Index nearest_vertex(const Mesh& m, const Vec3& p) {
  Eigen::Index best = 0;
  (m.vertices.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return best;
}

class Writer {
 public:
  void u8(int v) { out_.push_back(static_cast<char>(static_cast<uint8_t>(v))); }
  void u16(int v) {
    u8(v & 0xFF);
    u8((v >> 8) & 0xFF);
  }
  void i8(double v) { u8(static_cast<int8_t>(std::clamp(std::lround(v), -128L, 127L))); }
  void i16(double v) { u16(static_cast<uint16_t>(static_cast<int16_t>(std::clamp(std::lround(v), -32768L, 32767L)))); }
  void i8_vector(const Vec3& v) {
    for (int k = 0; k < 3; ++k) i8(v[k]);
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

}  // namespace

uint8_t Bytes::u8() { return at_ < size_ ? data_[at_++] : 0; }

uint16_t Bytes::u16() {
  const uint16_t lo = u8();
  return static_cast<uint16_t>(lo | (u8() << 8));
}

double Bytes::f64() {
  uint64_t bits = 0;
  for (int k = 0; k < 8; ++k) bits |= static_cast<uint64_t>(u8()) << (8 * k);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

Mesh decode_mesh(Bytes& in) {
  const uint8_t flags = in.u8();
  const bool raw = flags & 1, colours = flags & 2;
  const double step = step_of(flags >> 4);
  size_t v = std::min<size_t>(in.u16(), kMaxVertices);
  size_t t = std::min<size_t>(in.u16(), kMaxTriangles);
  // A count the bytes cannot fill would only add zeros: take what is there.
  v = std::min(v, in.left() / (raw ? 24 : 6));
  Mesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v), 3);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.vertices(i, k) = raw ? in.f64() : in.i16() * step;
  t = std::min(t, in.left() / 6);
  m.triangles.resize(static_cast<Eigen::Index>(t), 3);
  for (Eigen::Index i = 0; i < m.triangles.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.triangles(i, k) = static_cast<int>(in.u16() % (v + 1));
  if (colours) {
    m.vertex_colours.resize(m.vertices.rows(), 3);
    for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
      for (int k = 0; k < 3; ++k) m.vertex_colours(i, k) = in.u8() / 255.0;
  }
  return m;
}

DetectOptions decode_detect_options(Bytes& in) {
  // default_texture_models() is parsed once; the options copy it.
  static const DetectOptions defaults;
  DetectOptions o = defaults;
  const uint8_t flags = in.u8();
  const Vec3 up = i8_vector(in), front = i8_vector(in);
  if (flags & 1) o.frame.up_hint = up;
  if (flags & 2) o.frame.front_hint = front;
  o.refine_pitch = !(flags & 4);
  return o;
}

RigInputs decode_rig_inputs(Bytes& in, const Mesh& mesh) {
  RigInputs r;
  const Eigen::Index n = mesh.vertices.rows();
  const double diag = diagonal(mesh);
  for (LandmarkPoint& p : r.landmarks.points) {
    const uint16_t k = in.u16();
    const Vec3 offset = i8_vector(in) * (diag / 512);
    if (k == kMissing || n == 0) continue;
    // As the bindings and rig files give them: a position, no vertex index.
    p.found = true;
    p.position = vertex(mesh, k % n) + offset;
    p.confidence = 1.0;
  }
  const Vec3 up = i8_vector(in), front = i8_vector(in);
  set_axes(r.frame, up, front);
  const uint16_t nose = in.u16();
  if (n > 0) r.frame.nose = vertex(mesh, nose % n);
  r.frame.width = diag * (in.u8() + 1) / 32.0;
  return r;
}

Pose decode_pose(Bytes& in, size_t muscles) {
  Pose p;
  p.contractions.resize(muscles);
  for (double& c : p.contractions) c = in.i8() / 32.0;
  p.jaw = in.i8() / 64.0;
  p.blink_L = in.i8() / 64.0;
  p.blink_R = in.i8() / 64.0;
  return p;
}

std::string encode_mesh(const Mesh& mesh, bool colours) {
  const double largest = mesh.vertices.rows() ? mesh.vertices.cwiseAbs().maxCoeff() : 0.0;
  int e = 0;
  while (e < 15 && largest / step_of(e) > 32767) ++e;
  Writer w;
  w.u8((e << 4) | (colours ? 2 : 0));
  w.u16(static_cast<int>(mesh.vertices.rows()));
  w.u16(static_cast<int>(mesh.triangles.rows()));
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
    for (int k = 0; k < 3; ++k) w.i16(mesh.vertices(i, k) / step_of(e));
  for (Eigen::Index i = 0; i < mesh.triangles.rows(); ++i)
    for (int k = 0; k < 3; ++k) w.u16(mesh.triangles(i, k));
  if (colours)
    for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
      for (int k = 0; k < 3; ++k) w.u8(static_cast<int>(std::lround(255 * mesh.vertex_colours(i, k))));
  return w.take();
}

std::string encode_detect_options(const DetectOptions& options) {
  Writer w;
  w.u8((options.frame.up_hint ? 1 : 0) | (options.frame.front_hint ? 2 : 0) | (options.refine_pitch ? 0 : 4));
  w.i8_vector(127 * options.frame.up_hint.value_or(Vec3::Zero()).normalized());
  w.i8_vector(127 * options.frame.front_hint.value_or(Vec3::Zero()).normalized());
  return w.take();
}

std::string encode_rig_inputs(const RigInputs& inputs, const Mesh& mesh) {
  const double unit = diagonal(mesh) / 512;
  Writer w;
  for (const LandmarkPoint& p : inputs.landmarks.points) {
    if (!p.found) {
      w.u16(kMissing);
      w.i8_vector(Vec3::Zero());
      continue;
    }
    const Eigen::Index k = nearest_vertex(mesh, p.position);
    w.u16(static_cast<int>(k));
    w.i8_vector((p.position - vertex(mesh, k)) / unit);
  }
  w.i8_vector(127 * inputs.frame.up);
  w.i8_vector(127 * inputs.frame.front);
  w.u16(static_cast<int>(nearest_vertex(mesh, inputs.frame.nose)));
  w.u8(static_cast<int>(std::clamp(std::lround(inputs.frame.width / diagonal(mesh) * 32 - 1), 0L, 255L)));
  return w.take();
}

std::string encode_pose(const Pose& pose) {
  Writer w;
  for (double c : pose.contractions) w.i8(32 * c);
  w.i8(64 * pose.jaw);
  w.i8(64 * pose.blink_L);
  w.i8(64 * pose.blink_R);
  return w.take();
}

}  // namespace facerig::fuzz
