#include "facerig/normals_at_scale.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace facerig {

namespace {

constexpr double kNodesPerRadius = 2;
constexpr double kMostNodesPerFace = 64;
// Nodes beyond the vertices' bounds on each side: the spread reaches one,
// the blur one more.
constexpr int kPad = 2;

// f(i, j, k, weight) for the 8 lattice nodes round the lattice point u (in
// steps from node (0, 0, 0)), with their trilinear weights.
template <class F>
void for_each_corner(const Vec3& u, F&& f) {
  const int i = static_cast<int>(u.x()), j = static_cast<int>(u.y()), k = static_cast<int>(u.z());
  const Vec3 t = u - Vec3(i, j, k);
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    f(i + di, j + dj, k + dk, (di ? t.x() : 1 - t.x()) * (dj ? t.y() : 1 - t.y()) * (dk ? t.z() : 1 - t.z()));
  }
}

}  // namespace

NormalsAtScale::NormalsAtScale(const Mesh& mesh, const Topology& topo, const std::vector<char>& over, double radius)
    : mesh_(mesh), topo_(topo), known_(static_cast<size_t>(mesh.vertices.rows())),
      done_(static_cast<size_t>(mesh.vertices.rows()), 0) {
  if (static_cast<Eigen::Index>(over.size()) != mesh.vertices.rows())
    throw InputError("normals at a scale: the mask needs one entry per vertex");
  if (!(radius > 0)) throw InputError("normals at a scale: the radius must be above 0");
  // Each triangle's normal, twice its area long (turned as its patch is
  // wound), at its centre: the surface's own normal, however finely or
  // unevenly it is cut.
  std::vector<std::pair<Vec3, Vec3>> faces;
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3i c = mesh.triangles.row(t).transpose();
    if (!topo.winding[t] || !(over[c[0]] || over[c[1]] || over[c[2]])) continue;
    const Vec3 centre = (mesh.vertices.row(c[0]) + mesh.vertices.row(c[1]) + mesh.vertices.row(c[2])).transpose() / 3;
    faces.emplace_back(centre, double(topo.winding[t]) * triangle_normal(mesh.vertices, c));
    lo = lo.cwiseMin(centre);
    hi = hi.cwiseMax(centre);
  }
  step_ = radius / kNodesPerRadius;
  const Vec3 size = hi - lo;
  // (no normals for a mesh so vast that its extent overflows: the pulls
  // then stay straight)
  if (faces.empty() || !size.allFinite() || !std::isfinite(step_)) return;
  // (at least the smallest lattice there is, two nodes and the pads an
  // axis: fuzz_rig's single triangle widened the step for ever)
  const double most = std::max(kMostNodesPerFace * double(faces.size()), std::pow(2.0 + 2 * kPad, 3));
  auto nodes = [&] {
    double n = 1;
    for (int a = 0; a < 3; ++a) n *= std::floor(size[a] / step_) + 1 + 2 * kPad;
    return n;
  };
  while (nodes() > most && std::isfinite(step_)) step_ *= 1.25;
  if (!std::isfinite(step_)) return;
  low_ = lo - Vec3::Constant(kPad * step_);
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::floor(size[a] / step_)) + 1 + 2 * kPad;
  sums_.assign(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2], Vec3::Zero());
  for (const auto& face : faces)
    for_each_node((face.first - low_) / step_, [&](size_t n, double w) { sums_[n] += w * face.second; });
  // (1, 2, 1) / 4 along each axis, line by line (a line's ends miss a
  // neighbour; the pad keeps the sums away from them)
  std::vector<Vec3> blurred(sums_.size());
  for (int a = 0; a < 3; ++a) {
    const size_t stride = a == 0 ? 1 : a == 1 ? size_t(dims_[0]) : size_t(dims_[0]) * dims_[1];
    const size_t line = size_t(dims_[a]) * stride;
    for (size_t outer = 0; outer < sums_.size(); outer += line)
      for (size_t first = outer; first < outer + stride; ++first) {
        const size_t last = first + line - stride;
        for (size_t n = first; n <= last; n += stride) {
          Vec3 b = 2 * sums_[n];
          if (n > first) b += sums_[n - stride];
          if (n < last) b += sums_[n + stride];
          blurred[n] = 0.25 * b;
        }
      }
    sums_.swap(blurred);
  }
}

template <class F>
void NormalsAtScale::for_each_node(const Vec3& u, F&& f) const {
  const int i = static_cast<int>(u.x()), j = static_cast<int>(u.y()), k = static_cast<int>(u.z());
  // (inside, as every face's centre is: the 8 nodes by offset from the
  // first, with no bounds to test; a vertex may lie outside)
  if (i >= 0 && j >= 0 && k >= 0 && i + 1 < dims_[0] && j + 1 < dims_[1] && k + 1 < dims_[2]) {
    const size_t first = static_cast<size_t>(node(i, j, k)), row = size_t(dims_[0]), layer = row * size_t(dims_[1]);
    for_each_corner(u, [&](int a, int b, int c, double w) {
      f(first + size_t(a - i) + size_t(b - j) * row + size_t(c - k) * layer, w);
    });
    return;
  }
  for_each_corner(u, [&](int a, int b, int c, double w) {
    if (const long n = node(a, b, c); n >= 0) f(static_cast<size_t>(n), w);
  });
}

long NormalsAtScale::node(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return -1;
  return (static_cast<long>(k) * dims_[1] + j) * dims_[0] + i;
}

Vec3 NormalsAtScale::operator()(int v) const {
  const int r = topo_.representative[static_cast<size_t>(v)];
  if (done_[static_cast<size_t>(r)]) return known_[static_cast<size_t>(r)];
  done_[static_cast<size_t>(r)] = 1;
  return known_[static_cast<size_t>(r)] = at(mesh_.vertices.row(r).transpose());
}

Vec3 NormalsAtScale::at(const Vec3& p) const {
  if (sums_.empty()) return Vec3::Zero();
  const Vec3 u = (p - low_) / step_;
  if (!(u.minCoeff() >= 0)) return Vec3::Zero();  // (NaN too)
  Vec3 sum = Vec3::Zero();
  for_each_node(u, [&](size_t n, double w) { sum += w * sums_[n]; });
  return sum.squaredNorm() > 0 ? Vec3(sum.normalized()) : Vec3::Zero();
}

}  // namespace facerig
