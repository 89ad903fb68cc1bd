#include "facerig/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "facerig/huge_pages.hpp"

namespace facerig {

Points vertex_normals(const Mesh& mesh, const Topology& topo) {
  Points normals = Points::Zero(mesh.vertices.rows(), 3);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (!topo.winding[t]) continue;
    const Eigen::Vector3i f = welded_triangle(mesh, topo, t);
    const Vec3 p[3] = {mesh.vertices.row(f[0]), mesh.vertices.row(f[1]), mesh.vertices.row(f[2])};
    const Vec3 cross = double(topo.winding[t]) * (p[1] - p[0]).cross(p[2] - p[0]);
    if (!(cross.norm() > 0)) continue;
    for (int c = 0; c < 3; ++c) normals.row(f[c]) += cross.transpose();
  }
  // (copies after every representative is done: one may come before its own)
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const double len = normals.row(v).norm();
    if (topo.representative[v] == v && len > 0) normals.row(v) /= len;
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v)
    if (topo.representative[v] != v) normals.row(v) = normals.row(topo.representative[v]);
  return normals;
}

SurfaceFields compute_surface_fields(const Mesh& mesh, const Topology& topo) {
  const Eigen::Index n = mesh.vertices.rows();
  SurfaceFields out;
  out.normals = zeros_on_huge_pages<Points>(n, 3);
  out.area = zeros_on_huge_pages<Eigen::VectorXd>(n, 1);
  Eigen::VectorXd angle_sum = zeros_on_huge_pages<Eigen::VectorXd>(n, 1);
  Points laplace = zeros_on_huge_pages<Points>(n, 3);  // sum of cot weights * (x_i - x_j)

  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    // Degenerate and doubled triangles are left out; flipped ones count with
    // their neighbours' winding, so the normals agree (Topology::winding).
    if (!topo.winding[t]) continue;
    const Eigen::Vector3i f = welded_triangle(mesh, topo, t);
    const Vec3 p[3] = {mesh.vertices.row(f[0]), mesh.vertices.row(f[1]), mesh.vertices.row(f[2])};
    const Vec3 cross = double(topo.winding[t]) * (p[1] - p[0]).cross(p[2] - p[0]);
    const double area = 0.5 * cross.norm();
    if (area <= 0) continue;
    double angle[3], cot[3];
    // |u x v| is twice the area at every corner: one cross product and
    // square root a triangle, not three.
    const double twice_area = 2 * area;
    for (int c = 0; c < 3; ++c) {
      const Vec3 u = p[(c + 1) % 3] - p[c], v = p[(c + 2) % 3] - p[c];
      const double cosine = u.dot(v);  // times |u| |v|, as the sine
      // The angles of a triangle sum to pi: one atan2 in three saved (they
      // were 5 % of the detector's time on the scan).
      angle[c] = c < 2 ? std::atan2(twice_area, cosine) : std::max(0.0, M_PI - angle[0] - angle[1]);
      cot[c] = twice_area > 1e-300 ? cosine / twice_area : 0.0;
    }
    const bool obtuse = angle[0] > M_PI / 2 || angle[1] > M_PI / 2 || angle[2] > M_PI / 2;
    for (int c = 0; c < 3; ++c) {
      const int i = f[c], j = f[(c + 1) % 3];
      out.normals.row(i) += cross.transpose();  // |cross| = 2 area: area weighting
      angle_sum[i] += angle[c];
      // Edge (i, j) is opposite corner k: its cot weight goes to both ends.
      const Vec3 e = p[c] - p[(c + 1) % 3];
      const double w = cot[(c + 2) % 3];
      laplace.row(i) += w * e.transpose();
      laplace.row(j) -= w * e.transpose();
      if (!obtuse) {
        // Voronoi part of the triangle around corner c (Meyer eq. 7).
        const double eij = (p[(c + 1) % 3] - p[c]).squaredNorm(), eik = (p[(c + 2) % 3] - p[c]).squaredNorm();
        out.area[i] += (eij * cot[(c + 2) % 3] + eik * cot[(c + 1) % 3]) / 8.0;
      } else {
        out.area[i] += angle[c] > M_PI / 2 ? area / 2 : area / 4;
      }
    }
  }

  out.angle_deficit = zeros_on_huge_pages<Eigen::VectorXd>(n, 1);
  out.gaussian = zeros_on_huge_pages<Eigen::VectorXd>(n, 1);
  out.mean = zeros_on_huge_pages<Eigen::VectorXd>(n, 1);
  out.normal_rate = zeros_on_huge_pages<Eigen::VectorXd>(n, 1);
  for (Eigen::Index v = 0; v < n; ++v) {
    if (topo.representative[v] != v || topo.face_offsets[v] == topo.face_offsets[v + 1]) continue;
    const double len = out.normals.row(v).norm();
    if (len > 0) out.normals.row(v) /= len;
    // On an open boundary the flat total is pi, not 2 pi (Meyer sec. 3.3 uses
    // the geodesic-curvature form); without it the rim would look like a cone.
    out.angle_deficit[v] = (topo.boundary[v] ? M_PI : 2 * M_PI) - angle_sum[v];
    if (out.area[v] > 0) {
      out.gaussian[v] = out.angle_deficit[v] / out.area[v];
      const Vec3 hn = laplace.row(v).transpose() / (2.0 * out.area[v]);  // = 2 H n
      out.mean[v] = topo.boundary[v] ? 0.0 : 0.5 * hn.dot(out.normals.row(v).transpose());
    }
  }
  // Each edge once, for both its ends (the rate is symmetric).
  for (Eigen::Index v = 0; v < n; ++v) {
    if (topo.representative[v] != v) continue;
    topo.for_each_neighbour(static_cast<int>(v), [&](int j) {
      if (j < v) return;
      const double d = (mesh.vertices.row(v) - mesh.vertices.row(j)).norm();
      if (!(d > 0)) return;
      const double rate = (out.normals.row(v) - out.normals.row(j)).norm() / d;
      out.normal_rate[v] = std::max(out.normal_rate[v], rate);
      out.normal_rate[j] = std::max(out.normal_rate[j], rate);
    });
  }
  for (Eigen::Index v = 0; v < n; ++v) {
    const int r = topo.representative[v];
    if (r == v) continue;
    out.normals.row(v) = out.normals.row(r);
    out.area[v] = out.area[r];
    out.angle_deficit[v] = out.angle_deficit[r];
    out.gaussian[v] = out.gaussian[r];
    out.mean[v] = out.mean[r];
    out.normal_rate[v] = out.normal_rate[r];
  }
  return out;
}

Eigen::VectorXi gaussian_sign(const SurfaceFields& fields, double flat_angle) {
  Eigen::VectorXi s(fields.angle_deficit.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double d = fields.angle_deficit[i];
    s[i] = std::abs(d) < flat_angle ? 0 : (d > 0 ? 1 : -1);
  }
  return s;
}

Eigen::VectorXd equalize_histogram(const Eigen::VectorXd& values) {
  const Eigen::Index n = values.size();
  std::vector<Eigen::Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return values[a] < values[b]; });
  Eigen::VectorXd out(n);
  // Ties share the mean rank, so a flat region maps to one value.
  for (Eigen::Index i = 0; i < n;) {
    Eigen::Index j = i;
    while (j < n && values[order[j]] == values[order[i]]) ++j;
    const double q = n > 1 ? 0.5 * (i + j - 1) / double(n - 1) : 0.5;
    for (Eigen::Index k = i; k < j; ++k) out[order[k]] = q;
    i = j;
  }
  return out;
}

}  // namespace facerig
