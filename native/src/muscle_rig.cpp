#include "facerig/muscle_rig.hpp"

namespace facerig {

namespace {

// The skin vertex nearest p.
Vec3 on_skin(const Mesh& mesh, const std::vector<char>& skin, const Vec3& p) {
  double best = 1e300;
  Vec3 at = p;
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    if (!skin[v]) continue;
    const double d2 = (mesh.vertices.row(v).transpose() - p).squaredNorm();
    if (d2 < best) { best = d2; at = mesh.vertices.row(v).transpose(); }
  }
  return at;
}

}  // namespace

MuscleRig build_muscle_rig(const Mesh& mesh, const std::vector<char>& skin, const Landmarks& landmarks,
                           const HeadFrame& frame) {
  MuscleRig rig;
  rig.muscles = place_face_muscles(landmarks, frame);
  // The muscle's ends onto the skin: placed from landmarks alone they float
  // a little in front of or behind it, and a cone whose axis runs under the
  // skin reaches it only near its ends. On the surface the cone's axis
  // follows the skin (a chord of it), as Waters' vectors do.
  for (LinearMuscle& m : rig.muscles.linear) {
    const double length = (m.insertion - m.origin).norm();
    m.origin = on_skin(mesh, skin, m.origin);
    m.insertion = on_skin(mesh, skin, m.insertion);
    const double scale = (m.insertion - m.origin).norm() / length;
    m.falloff_start *= scale;
    m.falloff_end *= scale;
  }
  for (const LinearMuscle& m : rig.muscles.linear) rig.fields.push_back(linear_field(m, mesh.vertices, &skin));
  for (const SphincterMuscle& m : rig.muscles.sphincters) rig.fields.push_back(sphincter_field(m, mesh.vertices, &skin));
  return rig;
}

}  // namespace facerig
