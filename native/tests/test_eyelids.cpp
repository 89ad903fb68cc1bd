// Eyelids on a made-up eye: a lid shell with an almond opening round an
// eyeball (a separate part), as film heads and the sample head have it.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "facerig/eyelids.hpp"
#include "facerig/face_rig.hpp"
#include "facerig/radial_rays.hpp"
#include "facerig/rig_json.hpp"
#include "facerig/sphere_fit.hpp"
#include "test_decimated.hpp"
#include "test_heads.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

struct Eye {
  Mesh mesh;
  Topology topo;
  std::vector<char> skin;
  Landmarks l;
  HeadFrame f;  // left +X, up +Y, front +Z
  int eyeball_first = 0;
};

// Lid skin: a sphere of radius `lid_radius` (an icosphere of `lid_levels`) about the eye's centre with the triangles
// in an almond in front cut out (|x| < 0.8, |y| < 0.35 (1 - (x/0.8)^2) on the
// unit sphere of directions) unless `closed`; eyeball: radius 1, same centre.
// With a `notch` (a radius of directions), a small hole is cut beyond the
// outer corner too, below the corner line, touching the opening. With a
// `spit` (where it ends, in x), a strip of lid skin juts from the inner
// corner along the upper rim, a slit above it, as a caruncle can (on a finer
// sphere, so that the slit and the strip are a few triangles across).
Eye eye(bool closed = false, double notch = 0, const Eigen::Vector2d& notch_at = {0.86, -0.05}, double spit = -1,
        double lid_radius = 1.25, int lid_levels = 4) {
  Eye e;
  const Mesh shell = icosphere(lid_radius, spit > -1 ? 5 : lid_levels);
  std::vector<Vec3> v;
  std::vector<Eigen::Vector3i> t;
  for (Eigen::Index i = 0; i < shell.vertices.rows(); ++i) v.push_back(shell.vertices.row(i).transpose());
  for (Eigen::Index i = 0; i < shell.triangles.rows(); ++i) {
    const Eigen::Vector3i c = shell.triangles.row(i).transpose();
    const Vec3 d = ((v[c[0]] + v[c[1]] + v[c[2]]) / 3).normalized();
    const double x = d.x() / 0.8;
    const double top = 0.35 * (1 - x * x);
    const bool in_spit = d.x() < spit && d.y() < top - 0.07 && (d.y() > top - 0.15 || d.x() < -0.7);
    if (!closed && d.z() > 0 && std::abs(x) < 1 && std::abs(d.y()) < top && !in_spit) continue;
    if (notch > 0 && d.z() > 0 && (Eigen::Vector2d(d.x(), d.y()) - notch_at).norm() < notch) continue;
    t.push_back(c);
  }
  const Mesh lids = make_mesh(v, t);
  const Mesh ball = icosphere(1.0, 3);
  e.eyeball_first = static_cast<int>(lids.vertices.rows());
  e.mesh = combine(lids, ball);
  e.topo = build_topology(e.mesh, 1e-9);
  e.skin = largest_part_mask(e.mesh, e.topo);
  e.f.width = 6;
  e.f.nose = Vec3(0, -0.5, 2.5);
  // Both eyes' corners at this one eye (the lids are built per eye).
  const Vec3 inner(-0.95, 0, 0.8), outer(0.95, 0, 0.8);
  for (auto [k, p] : {std::pair{Landmark::eye_inner_L, inner}, std::pair{Landmark::eye_outer_L, outer},
                      std::pair{Landmark::eye_inner_R, outer}, std::pair{Landmark::eye_outer_R, inner}}) {
    e.l[k].found = true;
    e.l[k].position = p;
  }
  return e;
}

TEST(SphereFit, ExactOnASphereAndRefusesTooFewPoints) {
  const Mesh s = icosphere(2.5, 2, Vec3(1, -2, 3));
  const Sphere fit = fit_sphere(s.vertices);
  EXPECT_TRUE(fit.centre.isApprox(Vec3(1, -2, 3), 1e-9));
  EXPECT_NEAR(fit.radius, 2.5, 1e-9);
  EXPECT_LT(fit.rms_error, 1e-9);
  EXPECT_EQ(fit_sphere(s.vertices.topRows(3)).radius, 0.0);
}

TEST(SphereFit, ConcentrationSaysHowFarRoundTheSphereThePointsGo) {
  const Mesh s = icosphere(2.0, 3, Vec3(1, 0, 0));
  EXPECT_LT(fit_sphere(s.vertices).concentration, 0.05);
  std::vector<int> front, cap;
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) {
    if (s.vertices(i, 2) >= 0) front.push_back(static_cast<int>(i));
    if (s.vertices(i, 2) >= 1.8) cap.push_back(static_cast<int>(i));
  }
  auto rows = [&](const std::vector<int>& idx) {
    Points p(static_cast<Eigen::Index>(idx.size()), 3);
    for (size_t k = 0; k < idx.size(); ++k) p.row(static_cast<Eigen::Index>(k)) = s.vertices.row(idx[k]);
    return p;
  };
  EXPECT_NEAR(fit_sphere(rows(front)).concentration, 0.5, 0.05);
  EXPECT_GT(fit_sphere(rows(cap)).concentration, 0.9);
}

// Every vertex of `part` (a part of e's mesh round `centre`) moved along its
// direction from the centre by Gaussian noise of `share` of its distance.
void jitter_radially(Eye& e, int part, const Vec3& centre, double share, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, share);
  for (Eigen::Index v = 0; v < e.mesh.vertices.rows(); ++v)
    if (e.topo.part[v] == part) {
      const Vec3 p = e.mesh.vertices.row(v).transpose();
      e.mesh.vertices.row(v) = (centre + (p - centre) * (1 + g(rng))).transpose();
    }
}

TEST(Eyelids, ANoisyEyeballIsStillThePivotAndALashCardIsNot) {
  // A scan's noise (ICT's eyeballs jittered by 0.1 % of the head's size)
  // misfits the eyeball's sphere by 6 % of its radius; a lash card curved
  // over the upper lid fitted some larger sphere to 3-8 %, and became the
  // pivot, 1.6 cm off on ICT 7000. The card here curves on a sphere of
  // radius 1.6 round a point near the eye, with 3 % noise.
  Eye e = eye();
  const Mesh ball = icosphere(1.6, 3, Vec3(0, 0.2, 0.2));
  std::vector<Vec3> v;
  std::vector<Eigen::Vector3i> t;
  for (Eigen::Index i = 0; i < ball.vertices.rows(); ++i) v.push_back(ball.vertices.row(i).transpose());
  const Vec3 way = Vec3(0, 0.6, 0.8);
  for (Eigen::Index i = 0; i < ball.triangles.rows(); ++i) {
    const Eigen::Vector3i c = ball.triangles.row(i).transpose();
    const Vec3 d = ((v[c[0]] + v[c[1]] + v[c[2]]) / 3 - Vec3(0, 0.2, 0.2)).normalized();
    if (d.dot(way) > std::cos(25 * M_PI / 180)) t.push_back(c);
  }
  // (only the cap's own vertices: unused ones would each be a part)
  std::vector<int> index(v.size(), -1);
  std::vector<Vec3> used;
  for (Eigen::Vector3i& c : t)
    for (int k = 0; k < 3; ++k) {
      if (index[c[k]] < 0) {
        index[c[k]] = static_cast<int>(used.size());
        used.push_back(v[c[k]]);
      }
      c[k] = index[c[k]];
    }
  Mesh with_card = combine(e.mesh, make_mesh(used, t));
  e.mesh = std::move(with_card);
  e.topo = build_topology(e.mesh, 1e-9);
  e.skin = largest_part_mask(e.mesh, e.topo);
  const int eyeball = e.topo.part[e.eyeball_first];
  jitter_radially(e, eyeball, Vec3::Zero(), 0.06, 1);
  jitter_radially(e, e.topo.part[e.mesh.vertices.rows() - 1], Vec3(0, 0.2, 0.2), 0.03, 2);
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  EXPECT_EQ(lid.centre_from, "eyeball part");
  EXPECT_LT(lid.centre.norm(), 0.05) << lid.centre.transpose();
  EXPECT_NEAR(lid.radius, 1.0, 0.05);
  EXPECT_EQ(lid.eyeball_parts, std::vector<int>{eyeball});
}

TEST(Eyelids, PivotIsTheEyeballAndTheRimsBoundTheOpening) {
  const Eye e = eye();
  const EyelidRig rig = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f);
  const Eyelid& lid = rig.left;
  EXPECT_EQ(lid.centre_from, "eyeball part");
  EXPECT_LT(lid.centre.norm(), 1e-6);
  EXPECT_NEAR(lid.radius, 1.0, 1e-3);
  ASSERT_EQ(lid.eyeball_parts.size(), 1u);
  EXPECT_EQ(lid.eyeball_parts[0], e.topo.part[e.eyeball_first]);
  ASSERT_GE(lid.upper_rim.size(), 4u);
  ASSERT_GE(lid.lower_rim.size(), 4u);
  for (int v : lid.upper_rim) EXPECT_GT(e.mesh.vertices(v, 1), -0.05);
  for (int v : lid.lower_rim) EXPECT_LT(e.mesh.vertices(v, 1), 0.05);
  EXPECT_TRUE(lid.note.empty());
  for (int v : lid.vertices) EXPECT_TRUE(e.skin[v]);  // the eyeball never moves
}

// The triangles of `m` whose centroid's direction from the origin has z
// above `z`, as a mesh of their own.
Mesh front_cap(const Mesh& m, double z) {
  std::vector<Vec3> v;
  std::vector<Eigen::Vector3i> t;
  std::map<int, int> index;
  for (Eigen::Index i = 0; i < m.triangles.rows(); ++i) {
    const Eigen::Vector3i c = m.triangles.row(i).transpose();
    if (((vertex(m, c[0]) + vertex(m, c[1]) + vertex(m, c[2])) / 3).normalized().z() <= z) continue;
    Eigen::Vector3i out;
    for (int k = 0; k < 3; ++k) {
      const auto [it, added] = index.emplace(c[k], static_cast<int>(v.size()));
      if (added) v.push_back(vertex(m, c[k]));
      out[k] = it->second;
    }
    t.push_back(out);
  }
  return make_mesh(v, t);
}

TEST(Eyelids, AnEyeballBulgingPastTheFittedSphereIsStillTheEye) {
  // A sclera centred a fifth of the radius in front of the fitted eyeball
  // (reaching 1.15 radii out, as ICT's scleras and irises reach 1.11-1.19
  // past its eye patch's sphere) is the eye too, and never moves; a cap in
  // front of it (an occlusion shell) is not. The rig keeps the eye's parts
  // still; other parts lying on the skin follow it.
  const Eye plain = eye();
  Eye e = plain;
  const int sclera_first = static_cast<int>(e.mesh.vertices.rows());
  e.mesh = combine(e.mesh, icosphere(0.95, 3, Vec3(0, 0, 0.2)));
  // An outer shell set farther forwards, half of it beyond 1.07 radii (ICT's
  // outer eye shell lies at a median 1.03-1.06; at 1.05 three identities in
  // 300 left it out, and it moved with the blink)
  const int shell_first = static_cast<int>(e.mesh.vertices.rows());
  e.mesh = combine(e.mesh, icosphere(0.9, 2, Vec3(0, 0, 0.58)));
  const int cap_first = static_cast<int>(e.mesh.vertices.rows());
  Mesh cap = front_cap(icosphere(1.05, 3), 0.8);
  cap.vertices.col(2) *= 1.08;  // (a shell, not modelled on a sphere)
  e.mesh = combine(e.mesh, cap);
  e.topo = build_topology(e.mesh, 1e-9);
  e.skin = largest_part_mask(e.mesh, e.topo);
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  EXPECT_NEAR(lid.radius, 1.0, 1e-3);  // (the fitted eyeball is still the pivot)
  const auto has = [&](int v) {
    return std::count(lid.eyeball_parts.begin(), lid.eyeball_parts.end(), e.topo.part[v]) > 0;
  };
  EXPECT_TRUE(has(e.eyeball_first));
  EXPECT_TRUE(has(sclera_first));
  EXPECT_TRUE(has(shell_first));
  EXPECT_FALSE(has(cap_first));
  for (int v : lid.vertices) EXPECT_TRUE(e.skin[v]);  // (the rig keeps the eye's parts still, not following the lids)
}

TEST(Eyelids, AFullBlinkClosesTheEyeWithoutEnteringTheEyeball) {
  const Eye e = eye();
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  const double open = eyelid_gap(e.mesh.vertices, lid);
  EXPECT_GT(open, 0.4);
  Points half = e.mesh.vertices, closed = e.mesh.vertices;
  blink(half, lid, 0.5);
  blink(closed, lid, 1.0);
  const double mid = eyelid_gap(half, lid), shut = eyelid_gap(closed, lid);
  EXPECT_LT(mid, 0.8 * open);
  EXPECT_GT(mid, shut);
  EXPECT_LT(shut, 0.02);  // 1 % of an inter-ocular distance of about 2 eye widths
  for (int v : lid.vertices) EXPECT_GE(closed.row(v).norm(), 1.0) << v;
  // The upper lid comes down most: the rims meet nearer the lower rim.
  double upper = 0, lower = 0;
  for (int v : lid.upper_rim) upper += e.mesh.vertices(v, 1) - closed(v, 1);
  for (int v : lid.lower_rim) lower += closed(v, 1) - e.mesh.vertices(v, 1);
  EXPECT_GT(upper / lid.upper_rim.size(), 2 * lower / lid.lower_rim.size());
  // Blink 0 leaves everything as it was.
  Points none = e.mesh.vertices;
  blink(none, lid, 0.0);
  EXPECT_EQ(none, e.mesh.vertices);
}

TEST(Eyelids, RimsOfAFewVerticesStillMeet) {
  // ICT's neutral head decimated by OpenMesh's quadric decimater to 35 % of
  // its triangles: 6-9 vertices a rim. The right eye closed to 1.53 % IOD,
  // where one rim's straight edges sagged inside the curve the other's
  // vertices meet on; its rim vertices now go onto the other rim's edges.
  FACERIG_REQUIRE_HEAD(kIct);
  const Mesh mesh = decimated(*load_head(kIct), 0.35);
  const Detection d = detect_landmarks(mesh);
  const FaceRig rig = build_face_rig(mesh, d);
  const double iod = (d.landmarks[Landmark::eye_outer_L].position - d.landmarks[Landmark::eye_outer_R].position).norm();
  Points closed = mesh.vertices;
  for (const Eyelid* lid : {&rig.eyelids.left, &rig.eyelids.right}) {
    ASSERT_GE(lid->upper_rim.size(), 2u);
    ASSERT_GE(lid->lower_rim.size(), 2u);
    EXPECT_LE(lid->upper_rim.size() + lid->lower_rim.size(), 20u);  // (coarse, as meant)
    blink(closed, *lid, 1.0);
  }
  for (const Eyelid* lid : {&rig.eyelids.left, &rig.eyelids.right}) {
    EXPECT_LE(eyelid_gap(closed, *lid), 0.01 * iod);
    for (int v : lid->vertices)  // (lid skin that starts outside the eyeball stays outside)
      if ((mesh.vertices.row(v).transpose() - lid->centre).norm() > lid->radius)
        EXPECT_GE((closed.row(v).transpose() - lid->centre).norm(), lid->radius) << v;
  }
  EXPECT_EQ(turned_over_count(mesh, closed), 0);
}

TEST(Eyelids, TheGapIsMeasuredBetweenTheRimsVerticesOutToTheSpansEnds) {
  // Each rim's vertices lie beyond the span the gap is measured over (the
  // rims' common span less 5 % at each end), the upper rim a chord right
  // across it a unit above the lower. On ICT decimated to a seventh such
  // chords from a rim's end at the corner left up to 7 % IOD open, measured
  // as under 1 % at the vertices alone.
  Eyelid lid;  // (centre 0, axis -x: s = -x)
  auto at = [](double s, double y) { return Vec3(-s, y, 1); };
  Points x(4, 3);
  x << at(-1, 1).transpose(), at(1, 1).transpose(), at(-0.5, 0).transpose(), at(0.5, 0).transpose();
  lid.upper_rim = {0, 1};
  lid.lower_rim = {2, 3};
  EXPECT_NEAR(eyelid_gap(x, lid), 1.0, 1e-12);
  x.row(2) = at(-0.5, 1).transpose(), x.row(3) = at(0.5, 1).transpose();
  EXPECT_NEAR(eyelid_gap(x, lid), 0.0, 1e-12);
}

// Eyeball vertices seen through the opening at rest (no lid skin in front of
// them, on the ray from the eye's centre) that the closed lid leaves in
// front of it, and how many were seen.
std::pair<int, int> showing_through(const Eye& e, const Eyelid& lid, const Points& closed) {
  std::vector<Eigen::Vector3i> skin;
  for (Eigen::Index t = 0; t < e.mesh.triangles.rows(); ++t)
    if (e.skin[e.mesh.triangles(t, 0)]) skin.push_back(e.mesh.triangles.row(t).transpose());
  std::vector<Vec3> ahead, directions;
  for (Eigen::Index v = e.eyeball_first; v < e.mesh.vertices.rows(); ++v) {
    const Vec3 p = e.mesh.vertices.row(v).transpose() - lid.centre;
    if (p.dot(e.f.front) > 0) ahead.push_back(p), directions.push_back(p.normalized());
  }
  const RadialRays at_rest(lid.centre, lid.axis, e.f.front, e.mesh.vertices, skin, directions),
      shut(lid.centre, lid.axis, e.f.front, closed, skin, directions);
  int seen = 0, through = 0;
  for (const Vec3& p : ahead) {
    if (at_rest.outermost(p.normalized())) continue;
    ++seen;
    const auto hit = shut.outermost(p.normalized());
    through += hit && hit->distance < p.norm();
  }
  return {through, seen};
}

TEST(Eyelids, AClosedLidOfAFewLargeTrianglesStillCoversTheCornea) {
  // A coarse lid shell lying close round the eyeball (radius 1.06, its
  // triangles a third of the radius across), and a cornea bulging 8 % past
  // the eyeball's sphere in front: the lid's vertices keep off the sphere,
  // but its triangles are chords, and the cornea showed through the closed
  // lid between them (as on ICT heads decimated to a seventh).
  Eye e = eye(false, 0, {0.86, -0.05}, -1, 1.06, 2);
  for (Eigen::Index v = e.eyeball_first; v < e.mesh.vertices.rows(); ++v) {
    const Vec3 p = e.mesh.vertices.row(v).transpose();
    const double z = p.normalized().z();
    if (z > 0.7) e.mesh.vertices.row(v) = (p * (1 + 0.08 * std::sin(M_PI / 2 * (z - 0.7) / 0.3))).transpose();
  }
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  ASSERT_FALSE(lid.vertices.empty());
  Points closed = e.mesh.vertices;
  blink(closed, lid, 1.0);
  const auto [through, seen] = showing_through(e, lid, closed);
  EXPECT_GT(seen, 20);
  EXPECT_EQ(through, 0);
  EXPECT_LE(eyelid_gap(closed, lid), 0.01 * 1.9);  // (1 % of the corners' distance, the IOD here)
  EXPECT_EQ(turned_over_count(e.mesh, closed), 0);
}

// Triangles near the lid that a full blink turns over.
int turned_over(const Eye& e, const Eyelid& lid) {
  Points closed = e.mesh.vertices;
  blink(closed, lid, 1.0);
  return turned_over_count(e.mesh, closed);
}

TEST(Eyelids, UntanglingMendsFoldsWhereTheRimsZigzag) {
  // The lid vertices near the opening pushed about along the axis and
  // round it, so the rims zigzag and run steeply in places, as scanned and
  // sculpted lids do.
  Eye e = eye();
  for (Eigen::Index v = 0; v < e.eyeball_first; ++v) {
    const Vec3 p = e.mesh.vertices.row(v);
    if (p.z() < 0.6 || std::abs(p.x()) > 1.1) continue;
    const double h = std::sin(12.9898 * v) * 43758.5453;
    const double a = h - std::floor(h), b = 10 * a - std::floor(10 * a);
    e.mesh.vertices.row(v) += 0.03 * Vec3(a - 0.5, b - 0.5, 0).transpose();
  }
  EyelidOptions stiff_only;
  stiff_only.untangle_rounds = 0;
  stiff_only.mend_rounds = 0;
  const int stiffened = turned_over(e, build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f, stiff_only).left);
  // Mending alone (no Laplacian untangling) mends them too.
  EyelidOptions mend_only;
  mend_only.untangle_rounds = 0;
  EXPECT_EQ(turned_over(e, build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f, mend_only).left), 0);
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  const int untangled = turned_over(e, lid);
  EXPECT_GT(stiffened, 0);  // 6 as written
  EXPECT_EQ(untangled, 0);
  // The rims still meet, and nothing enters the eyeball.
  Points closed = e.mesh.vertices;
  blink(closed, lid, 1.0);
  EXPECT_LT(eyelid_gap(closed, lid), 0.02);
  for (int v : lid.vertices) EXPECT_GE(closed.row(v).norm(), 1.0) << v;
}

TEST(Eyelids, ASmallHoleBeyondACornerDoesNotSplitTheRimsThere) {
  // The hole's edge joins the opening's at the outer corner and reaches
  // farther along the axis than the opening: split at the farthest vertex,
  // the lower rim's outer part went to the upper (ICT 7408's right eye
  // stayed open 4.7 % IOD).
  const Eye e = eye(false, 0.04, {0.83, -0.05});
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  for (int v : lid.upper_rim) EXPECT_GT(e.mesh.vertices(v, 1), -0.05) << v;
  Points closed = e.mesh.vertices;
  blink(closed, lid, 1.0);
  EXPECT_LT(eyelid_gap(closed, lid), 0.012);  // 0.009 without the hole; 0.018 split there
}

TEST(Eyelids, SkinJuttingIntoTheOpeningAlongOneRimIsNotTakenForTheOther) {
  // The lower rim's way runs out along the spit's top and back along its
  // bottom. Taken for the lower rim there, the spit left almost no opening
  // to close: open 0.196 (ICT 7721's right caruncle: 5.3 % IOD).
  const double spit_end = -0.3;
  const Eye e = eye(false, 0, {}, spit_end);
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  for (int v : lid.lower_rim) {
    const Vec3 d = e.mesh.vertices.row(v).transpose().normalized();
    if (d.x() > -0.55 && d.x() < -0.3) EXPECT_LT(d.y(), 0) << v;  // (the spit lies above the middle there)
  }
  Points closed = e.mesh.vertices;
  blink(closed, lid, 1.0);
  // About 1 % IOD: where the spit meets the lower lid, the rims close over a short way.
  EXPECT_LT(eyelid_gap(closed, lid), 0.025);
  EXPECT_EQ(turned_over(e, lid), 0);
}

TEST(Eyelids, ABlinkSlidesAlongTheAxisInProportion) {
  Eyelid lid;
  lid.centre = Vec3(0, 0, 0);
  lid.axis = Vec3(-1, 0, 0);
  lid.vertices = {0};
  lid.turn = {0.0};
  lid.stretch = {0.0};
  lid.slide = {0.3};
  Points x(1, 3);
  x << 0.5, 0.2, 1.0;
  blink(x, lid, 0.5);
  EXPECT_TRUE(x.row(0).isApprox(Eigen::RowVector3d(0.35, 0.2, 1.0), 1e-12));
}

TEST(Eyelids, OnANoisySurfaceTheOpeningIsFoundWhereToldAndClosedWhereTheMeshIs) {
  // Noise of about a tenth of the lid's edge. Told to look for the
  // opening at the eye as modelled (what smoothing aims at), the rims are the
  // clean eye's vertices, and the turns still close the noisy lid; the clean
  // eye's own lid, turns worked out at the clean places, leaves it open by
  // about the noise.
  const Eye clean = eye();
  Eye noisy = clean;
  noisy.mesh = jittered(clean.mesh, 0.002, 3);
  const Eyelid own = build_eyelids(clean.mesh, clean.topo, clean.skin, clean.l, clean.f).left;
  const Eyelid lid =
      build_eyelids(noisy.mesh, noisy.topo, noisy.skin, noisy.l, noisy.f, {}, nullptr, &clean.mesh.vertices).left;
  auto as_set = [](const std::vector<int>& rim) { return std::set<int>(rim.begin(), rim.end()); };
  EXPECT_EQ(as_set(lid.upper_rim), as_set(own.upper_rim));
  EXPECT_EQ(as_set(lid.lower_rim), as_set(own.lower_rim));
  auto closed_gap = [&](const Eyelid& l) {
    Points closed = noisy.mesh.vertices;
    blink(closed, l, 1.0);
    return eyelid_gap(closed, l);
  };
  EXPECT_GT(eyelid_gap(noisy.mesh.vertices, lid), 0.4);
  EXPECT_LT(closed_gap(lid), 0.02);
  EXPECT_GT(closed_gap(own), 0.02);
}

TEST(Eyelids, ABlinkOverAPoseHoldsBackThePullThatWouldKeepItOpen) {
  // The brow raisers' pull, as a field lifting the upper half of the head:
  // the blink turned on top of it leaves the eye open by about the lift;
  // over it, the rims meet as at rest and skin far from them keeps its pull.
  const Eye e = eye();
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  ASSERT_FALSE(lid.hold_vertices.empty());
  Points pulled = e.mesh.vertices;
  for (Eigen::Index v = 0; v < pulled.rows(); ++v)
    if (e.skin[v]) pulled(v, 1) += 0.15 * std::clamp(pulled(v, 1) / 0.5, 0.0, 1.0);
  Points on_top = pulled, over = pulled, none = pulled;
  blink(on_top, lid, 1.0);
  blink_over(over, e.mesh.vertices, lid, 1.0);
  blink_over(none, e.mesh.vertices, lid, 0.0);
  EXPECT_GT(eyelid_gap(on_top, lid), 0.04);
  EXPECT_LT(eyelid_gap(over, lid), 0.02);
  EXPECT_EQ(none, pulled);
  std::set<int> near(lid.hold_vertices.begin(), lid.hold_vertices.end());
  near.insert(lid.vertices.begin(), lid.vertices.end());
  int far = 0;
  for (Eigen::Index v = 0; v < pulled.rows(); ++v)
    if (e.skin[v] && !near.count(static_cast<int>(v))) {
      EXPECT_EQ(over.row(v), pulled.row(v)) << v;
      ++far;
    }
  EXPECT_GT(far, 100);
  // Nothing pulled: the blink over the pose is the blink.
  Points rest = e.mesh.vertices, plain = e.mesh.vertices;
  blink(plain, lid, 0.7);
  blink_over(rest, e.mesh.vertices, lid, 0.7);
  EXPECT_EQ(rest, plain);
}

TEST(Eyelids, OpeningWiderThanModelledTurnsNothingOver) {
  // A blink below 0 (ARKit's eyeWide: -0.25). With the caruncle's strip
  // along the upper rim, the full blink's turns taken the other way folded
  // 10 triangles at -0.5.
  const Eye e = eye(false, 0, {0.86, -0.05}, -0.3);
  const EyelidOptions o;
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f, o).left;
  ASSERT_EQ(lid.widen_turn.size(), lid.vertices.size());
  Eyelid as_closing = lid;
  as_closing.widen_turn.clear();
  Points before = e.mesh.vertices;
  blink(before, as_closing, -o.widest);
  ASSERT_GT(turned_over_count(e.mesh, before), 0);
  for (double amount : {-0.25, -o.widest}) {
    Points x = e.mesh.vertices;
    blink(x, lid, amount);
    EXPECT_EQ(turned_over_count(e.mesh, x), 0) << amount;
    // Wider: the upper rim up, the lower down; and only turned, so no lid
    // vertex comes nearer the eye's centre.
    double up = 0, down = 0;
    for (int v : lid.upper_rim) up += x(v, 1) - e.mesh.vertices(v, 1);
    for (int v : lid.lower_rim) down += e.mesh.vertices(v, 1) - x(v, 1);
    EXPECT_GT(up, 0) << amount;
    EXPECT_GT(down, 0) << amount;
    for (int v : lid.vertices)
      EXPECT_NEAR((x.row(v) - lid.centre.transpose()).norm(), (e.mesh.vertices.row(v) - lid.centre.transpose()).norm(), 1e-12);
  }
}

TEST(Eyelids, HalfWayClosedNothingTurnsOverEither) {
  // MakeHuman's coarse head: its full blink folds nothing, but each lid
  // vertex goes its own way there, and on the way 2-6 triangles of the
  // upper lids turned over (a blink of 0.6-0.9). The way is mended at every
  // sixteenth (the add-on's blink keys lie on those).
  FACERIG_REQUIRE_HEAD(kMakeHuman);
  const Mesh& mesh = *load_head(kMakeHuman);
  const FaceRig rig = build_face_rig(mesh, detect_as_in_file(kMakeHuman));
  for (const Eyelid* lid : {&rig.eyelids.left, &rig.eyelids.right}) {
    ASSERT_FALSE(lid->vertices.empty());
    ASSERT_EQ(lid->path_knots, kPathKnots);
    ASSERT_EQ(lid->path_offsets.size(), kPathKnots * lid->path_vertices.size());
  }
  int straight_folds = 0;
  for (double amount = 0.05; amount < 1; amount += 0.05) {
    Points x = mesh.vertices, straight = mesh.vertices;
    for (const Eyelid* lid : {&rig.eyelids.left, &rig.eyelids.right}) {
      blink(x, *lid, amount);
      Eyelid no_path = *lid;
      no_path.path_vertices.clear();
      no_path.path_offsets.clear();
      blink(straight, no_path, amount);
    }
    EXPECT_EQ(turned_over_count(mesh, x), 0) << amount;
    straight_folds += turned_over_count(mesh, straight);
  }
  EXPECT_GT(straight_folds, 0);
  // Open and closed are as they were: the offsets are for the way only.
  Points closed = mesh.vertices, no_path_closed = mesh.vertices;
  Eyelid no_path = rig.eyelids.left;
  no_path.path_vertices.clear();
  no_path.path_offsets.clear();
  blink(closed, rig.eyelids.left, 1.0);
  blink(no_path_closed, no_path, 1.0);
  EXPECT_EQ(closed, no_path_closed);
  // The rig file keeps the way.
  const FaceRig back = rig_from_json(rig_to_json(rig), mesh);
  EXPECT_EQ(back.eyelids.left.path_vertices, rig.eyelids.left.path_vertices);
  Pose half;
  half.blink_L = half.blink_R = 0.6;
  EXPECT_TRUE(evaluate(back, mesh.vertices, half).isApprox(evaluate(rig, mesh.vertices, half), 1e-9));
  // A rig file written when the way had 3 knots (1/4, 1/2, 3/4) and did not
  // say so reads with 3: here the knots of this rig at those blinks.
  static_assert((kPathKnots + 1) % (kOldPathKnots + 1) == 0, "the old knots are among the new");
  auto old = nlohmann::json::parse(rig_to_json(rig));
  const int every = (kPathKnots + 1) / (kOldPathKnots + 1);
  for (const char* side : {"L", "R"}) {
    auto& lid = old["eyelids"][side];
    lid.erase("path_knots");
    nlohmann::json kept = nlohmann::json::array();
    for (size_t i = 0; i < lid["path_offsets"].size(); ++i)
      if ((i % kPathKnots + 1) % every == 0) kept.push_back(lid["path_offsets"][i]);
    lid["path_offsets"] = kept;
  }
  const FaceRig three = rig_from_json(old.dump(), mesh);
  EXPECT_EQ(three.eyelids.left.path_knots, kOldPathKnots);
  Pose quarter;
  quarter.blink_L = quarter.blink_R = 0.25;
  EXPECT_TRUE(evaluate(three, mesh.vertices, quarter).isApprox(evaluate(rig, mesh.vertices, quarter), 1e-9));
}

TEST(Eyelids, AnEyeModelledClosedHasNothingToClose) {
  const Eye e = eye(true);
  const Eyelid lid = build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f).left;
  EXPECT_TRUE(lid.vertices.empty());
  EXPECT_NE(lid.note.find("modelled closed"), std::string::npos);
  EXPECT_EQ(eyelid_gap(e.mesh.vertices, lid), 0.0);
}

TEST(Eyelids, NeedTheEyeCorners) {
  Eye e = eye();
  e.l[Landmark::eye_outer_R].found = false;
  EXPECT_THROW(build_eyelids(e.mesh, e.topo, e.skin, e.l, e.f), InputError);
}

}  // namespace
}  // namespace facerig::testing
