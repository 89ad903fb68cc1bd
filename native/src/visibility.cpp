#include "facerig/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "facerig/huge_pages.hpp"

namespace facerig {

// The most cells along either side of the buffer (4 MB of depths at most).
constexpr double kMaxCells = 1024;

std::vector<char> visible_along(const Mesh& mesh, const Vec3& view, const Vec3& up, double pixel,
                                double tolerance, const std::vector<char>* occluders) {
  const Vec3 d = view.normalized();
  const Vec3 a = up.cross(d).normalized(), b = d.cross(a);
  const Eigen::Index n = mesh.vertices.rows();
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> screen(n, 3);  // (column, row, depth), in world units
  advise_huge_pages(screen.data(), sizeof(double) * static_cast<size_t>(screen.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 p = mesh.vertices.row(i).transpose();
    screen.row(i) << p.dot(a), p.dot(b), p.dot(d);
  }
  // The buffer covers the occluders only: what lies outside them is unseen
  // or, lying behind them all, needs no buffer.
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (occluders && !(*occluders)[mesh.triangles(t, 0)]) continue;
    for (int c = 0; c < 3; ++c) {
      const auto v = mesh.triangles(t, c);
      lo = lo.cwiseMin(Eigen::Vector2d(screen(v, 0), screen(v, 1)));
      hi = hi.cwiseMax(Eigen::Vector2d(screen(v, 0), screen(v, 1)));
    }
  }
  std::vector<char> seen(static_cast<size_t>(n), 0);
  if (lo.x() > hi.x()) return seen;
  // Occluder triangles reaching far beyond the pixel's scale (a coarse or
  // broken mesh with a tiny head width) would make the buffer, and the time
  // to fill it, unbounded: coarser pixels then (found by fuzz_detect, which
  // spent minutes filling billions of cells).
  pixel = std::max(pixel, (hi - lo).maxCoeff() / kMaxCells);
  screen.leftCols(2) /= pixel;
  lo /= pixel;
  hi /= pixel;
  const double x0 = std::floor(lo.x()), y0 = std::floor(lo.y());
  const int w = static_cast<int>(hi.x() - x0) + 2, h = static_cast<int>(hi.y() - y0) + 2;
  std::vector<float> depth(static_cast<size_t>(w) * h, -std::numeric_limits<float>::infinity());
  auto cell = [&](int x, int y) -> float& { return depth[static_cast<size_t>(y) * w + x]; };

  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    if (occluders && !(*occluders)[mesh.triangles(t, 0)]) continue;
    Eigen::Vector3d px, py, pz;
    for (int c = 0; c < 3; ++c) {
      const auto v = mesh.triangles(t, c);
      px[c] = screen(v, 0) - x0;
      py[c] = screen(v, 1) - y0;
      pz[c] = screen(v, 2);
    }
    // Corners stamp their own cell so slivers thinner than a cell still occlude.
    for (int c = 0; c < 3; ++c) {
      float& z = cell(static_cast<int>(px[c]), static_cast<int>(py[c]));
      z = std::max(z, static_cast<float>(pz[c]));
    }
    const double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
    if (std::abs(area) < 1e-12) continue;
    const int xa = static_cast<int>(std::floor(px.minCoeff())), xb = static_cast<int>(std::ceil(px.maxCoeff()));
    const int ya = static_cast<int>(std::floor(py.minCoeff())), yb = static_cast<int>(std::ceil(py.maxCoeff()));
    // The barycentric weights are affine in the pixel centre (sx, sy):
    // l = l(origin) + dl/dx sx + dl/dy sy, so a row steps by one addition.
    auto affine = [&](int i, int j) {  // weight of the corner opposite edge (i, j), as (at 0, d/dx, d/dy)
      return Eigen::Vector3d((px[i] * py[j] - px[j] * py[i]) / area, (py[i] - py[j]) / area, (px[j] - px[i]) / area);
    };
    const Eigen::Vector3d w1 = affine(2, 0), w2 = affine(0, 1), w0 = Eigen::Vector3d(1, 0, 0) - w1 - w2;
    for (int y = std::max(ya, 0); y <= std::min(yb, h - 1); ++y) {
      const double sy = y + 0.5;
      // Each weight is affine along the row, >= 0 on one side of where it
      // crosses zero: the row is walked only between the crossings (with a
      // margin far above rounding, so the test below still decides each
      // pixel as before). Bounding boxes alone tested 4 times the pixels.
      constexpr double kMargin = 1e-6;  // pixels
      double from = std::max(xa, 0), to = std::min(xb, w - 1);
      for (const Eigen::Vector3d* l : {&w0, &w1, &w2}) {
        const double at = (*l)[0] + (*l)[2] * sy, slope = (*l)[1];
        if (slope > 0) from = std::max(from, std::ceil(-at / slope - 0.5 - kMargin));
        else if (slope < 0) to = std::min(to, std::floor(-at / slope - 0.5 + kMargin));
        else if (at < 0) to = from - 1;
      }
      if (from > to) continue;
      const int x_first = static_cast<int>(from), x_last = static_cast<int>(to);
      const double sx0 = x_first + 0.5;
      double l1 = w1[0] + w1[1] * sx0 + w1[2] * sy, l2 = w2[0] + w2[1] * sx0 + w2[2] * sy;
      for (int x = x_first; x <= x_last; ++x, l1 += w1[1], l2 += w2[1]) {
        const double l0 = 1 - l1 - l2;
        if (l0 < 0 || l1 < 0 || l2 < 0) continue;
        float& z = cell(x, y);
        z = std::max(z, static_cast<float>(l0 * pz[0] + l1 * pz[1] + l2 * pz[2]));
      }
    }
  }

  for (Eigen::Index i = 0; i < n; ++i) {
    // Tested before the cast: a loose vertex far outside (at 1e30) would not fit an int.
    const double fx = std::floor(screen(i, 0) - x0), fy = std::floor(screen(i, 1) - y0);
    if (!(fx >= 0 && fy >= 0 && fx < w && fy < h)) continue;
    seen[i] = screen(i, 2) >= cell(static_cast<int>(fx), static_cast<int>(fy)) - tolerance;
  }
  return seen;
}

}  // namespace facerig
