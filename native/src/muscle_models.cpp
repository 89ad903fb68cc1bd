#include "facerig/muscle_models.hpp"

#include <algorithm>
#include <cmath>

namespace facerig {

namespace {

// How much of its pull the bound leaves the skin at p (LinearMuscle::bound_band).
double within_bound(const LinearMuscle& m, const Vec3& p) {
  if (m.bound_normal.squaredNorm() == 0) return 1;
  const double t = std::min(1.0, std::abs((p - m.bound_point).dot(m.bound_across)) / m.bound_half);
  const double past = -((p - m.bound_point).dot(m.bound_normal) + m.bound_margin * t * t);
  if (past <= 0) return 1;
  if (!(past < m.bound_band)) return 0;
  const double u = 1 - past / m.bound_band;
  return u * u * (3 - 2 * u);
}

// The unit pull u bent towards the skin's surface (normal n) by `share`.
Vec3 along_skin(const Vec3& u, const Vec3& n, double share) {
  const Vec3 along = u - share * u.dot(n) * n;
  // (zero only for a full bend of a pull straight across the skin: there
  // the straight pull is the only direction there is)
  return along.squaredNorm() > 0 ? Vec3(along.normalized()) : u;
}

}  // namespace

VertexRuns vertex_runs(const Points& rest) {
  VertexRuns runs;
  for (Eigen::Index first = 0; first < rest.rows(); first += VertexRuns::kLength) {
    const Eigen::Index n = std::min(VertexRuns::kLength, rest.rows() - first);
    runs.low.push_back(rest.middleRows(first, n).colwise().minCoeff().transpose());
    runs.high.push_back(rest.middleRows(first, n).colwise().maxCoeff().transpose());
  }
  return runs;
}

MuscleField linear_field(const LinearMuscle& m, const Points& rest, const std::vector<char>* allowed,
                         const SkinNormal& skin_normal, const VertexRuns* runs) {
  const Vec3 axis = m.insertion - m.origin;
  const double length = axis.norm();
  if (!(length > 0)) throw InputError("muscle '" + m.name + "' has no length (origin = insertion)");
  if (!(m.falloff_end > m.falloff_start) || m.falloff_start <= 0)
    throw InputError("muscle '" + m.name + "' needs 0 < falloff_start < falloff_end");
  if (!(m.zone_angle > 0)) throw InputError("muscle '" + m.name + "' needs a zone angle above 0");
  if (m.bound_normal.squaredNorm() > 0 && !(m.bound_half > 0 && m.bound_margin >= 0 && m.bound_band >= 0))
    throw InputError("muscle '" + m.name + "' needs a bound with half > 0, margin >= 0 and band >= 0");
  if (!(m.along_skin >= 0 && m.along_skin <= 1))
    throw InputError("muscle '" + m.name + "' needs along_skin between 0 and 1");
  const bool bends = m.along_skin > 0;
  if (bends && !skin_normal)
    throw InputError("muscle '" + m.name + "' pulls along the skin: it needs the skin's normals");
  const Vec3 dir = axis / length;
  const double cos_zone = std::cos(m.zone_angle);
  MuscleField f;
  f.name = m.name;
  const double end2 = m.falloff_end * m.falloff_end, cos2_zone = cos_zone * cos_zone;
  // (a run whose box lies beyond the fall-off is skipped whole)
  for_each_unskipped(rest, runs, m.origin, end2, [&](Eigen::Index v) {
    if (allowed && !(*allowed)[v]) return;
    const Vec3 to = rest.row(v).transpose() - m.origin;
    // Most of the head lies beyond the fall-off or outside the cone: that
    // is told by squared lengths, with no root (the scan's rig: 4 % of its
    // build). On either border the field is zero, so how a tie falls
    // changes nothing.
    const double d2 = to.squaredNorm(), along = dir.dot(to);
    if (!(d2 > 0) || d2 >= end2) return;
    if (cos_zone >= 0 && (along <= 0 || along * along <= cos2_zone * d2)) return;
    const double d = std::sqrt(d2);
    const double c = along / d;
    if (c <= cos_zone) return;  // outside the cone (or behind the origin)
    const double bound = within_bound(m, rest.row(v).transpose());
    if (bound <= 0) return;
    const double mu = std::acos(std::min(1.0, c));
    const double angular = 0.5 * (1 + std::cos(M_PI * mu / m.zone_angle));
    const double radial = d < m.falloff_start ? std::cos((1 - d / m.falloff_start) * M_PI / 2)
                                              : 0.5 * (1 + std::cos(M_PI * (d - m.falloff_start) / (m.falloff_end - m.falloff_start)));
    const double amount = m.strength * length * angular * radial * bound;
    if (amount <= 0) return;
    f.vertices.push_back(static_cast<int>(v));
    f.displacement.push_back(bends ? amount * along_skin(-to / d, skin_normal(static_cast<int>(v)), m.along_skin)
                                   : Vec3(-amount * to / d));
  });
  return f;
}

MuscleField sphincter_field(const SphincterMuscle& m, const Points& rest, const std::vector<char>* allowed) {
  if (!(m.lx > 0 && m.ly > 0 && m.depth > 0))
    throw InputError("sphincter '" + m.name + "' needs positive semi-axes and depth");
  if (!(m.protrusion >= 0 && std::isfinite(m.protrusion)))
    throw InputError("sphincter '" + m.name + "': protrusion must be finite and not negative");
  if (m.protrusion > 0 && !(std::abs(m.forward.norm() - 1) < 1e-6))
    throw InputError("sphincter '" + m.name + "': a protrusion needs a unit forward direction");
  const Vec3 normal = m.axis_x.cross(m.axis_y).normalized();
  MuscleField f;
  f.name = m.name;
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    if (allowed && !(*allowed)[v]) continue;
    const Vec3 to = rest.row(v).transpose() - m.centre;
    const double h = to.dot(normal);
    if (std::abs(h) > m.depth) continue;
    const double x = to.dot(m.axis_x), y = to.dot(m.axis_y);
    const double r2 = x * x / (m.lx * m.lx) + y * y / (m.ly * m.ly), r = std::sqrt(r2);
    if (r >= 1) continue;
    const double in_depth = 1 - (h / m.depth) * (h / m.depth);
    Vec3 d = -m.strength * (1 - r) * (x * m.axis_x + y * m.axis_y);
    if (m.protrusion > 0) d += m.protrusion * (1 - r2) * (1 - r2) * m.forward;
    f.vertices.push_back(static_cast<int>(v));
    f.displacement.push_back(in_depth * in_depth * d);
  }
  return f;
}

void add_fields(Points& x, const std::vector<MuscleField>& fields, const std::vector<double>& contractions) {
  const size_t n = std::min(fields.size(), contractions.size());
  for (size_t k = 0; k < n; ++k) {
    const double c = contractions[k];
    if (c == 0) continue;
    if (!std::isfinite(c)) throw InputError("the contraction of '" + fields[k].name + "' is not finite");
    for (size_t i = 0; i < fields[k].vertices.size(); ++i)
      x.row(fields[k].vertices[i]) += c * fields[k].displacement[i].transpose();
  }
}

Points apply_fields(const Points& rest, const std::vector<MuscleField>& fields, const std::vector<double>& contractions) {
  if (contractions.size() != fields.size())
    throw InputError("one contraction per muscle: got " + std::to_string(contractions.size()) + " for " +
                     std::to_string(fields.size()) + " muscles");
  Points out = rest;
  add_fields(out, fields, contractions);
  return out;
}

}  // namespace facerig
