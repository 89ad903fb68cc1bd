// Bad and odd input (issue 6), as one table: each case names the input and
// what it must give, either an InputError whose one-line message says why
// (contains one of the listed words) or a detection that passes the case's
// check (the same landmarks as the clean head, scaled, within a tolerance).
// Every case that detects then builds the rig and poses it once, so nothing
// downstream crashes either. Cases on the real head (the Lee Perry-Smith
// scan of ../shared) skip with a message when ../shared is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "facerig/face_rig.hpp"
#include "facerig/landmarks.hpp"
#include "facerig/obj_reader.hpp"
#include "test_files.hpp"
#include "test_heads.hpp"
#include "test_meshes.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;

// ---- the input of a case --------------------------------------------------

struct Input {
  Mesh mesh;
  std::vector<Texture> textures;
  std::vector<std::string> problems;  // what loading the images reported (warnings for the user)
  std::string skip;                   // the case cannot run here: why
  Eigen::Index still_from = -1;       // vertices from this one on are not the head's: no pose may move them
};

// The scan (triangles, UVs, a 1024x1024 photo texture), or null.
const Mesh* scan() { return load_head(kLee).get(); }

Input no_scan() {
  Input in;
  in.skip = kLee.name + ": ../shared not found (expected " FACERIG_SOURCE_DIR "/../shared/data/" + kLee.obj + ")";
  return in;
}

Input of_mesh(Mesh m) {
  Input in;
  in.mesh = std::move(m);
  return in;
}

// The scan changed by `change` (geometry only: no textures).
Input scan_with(const std::function<void(Mesh&)>& change) {
  if (!scan()) return no_scan();
  Mesh m = *scan();
  change(m);
  return of_mesh(std::move(m));
}

// The scan as read, with the images of its materials.
const std::vector<Texture>& scan_textures() {
  static const std::vector<Texture> textures = load_material_textures(*scan());
  return textures;
}

// A mesh read back from an OBJ file, with its materials' images.
Input read_back(const std::filesystem::path& obj) {
  Input in;
  in.mesh = read_obj(obj.string());
  in.textures = load_material_textures(in.mesh, &in.problems);
  return in;
}

// The scan's OBJ copied into `dir` beside an MTL of our own (the OBJ names
// lee_perry_smith.mtl); mtl = "" writes no MTL at all.
std::filesystem::path scan_copy_with_mtl(const std::filesystem::path& dir, const std::string& mtl) {
  const std::filesystem::path obj = dir / "lee_perry_smith.obj";
  std::filesystem::copy_file(shared_data(kLee.obj), obj);
  if (!mtl.empty()) std::ofstream(dir / "lee_perry_smith.mtl") << mtl;
  return obj;
}

// Positions and polygons (0-based) as an OBJ file.
void write_obj(const std::filesystem::path& path, const Points& v, const std::vector<std::vector<int>>& polygons) {
  std::ofstream out(path);
  out.precision(17);
  for (Eigen::Index i = 0; i < v.rows(); ++i) out << "v " << v(i, 0) << " " << v(i, 1) << " " << v(i, 2) << "\n";
  for (const auto& p : polygons) {
    out << "f";
    for (int c : p) out << " " << c + 1;
    out << "\n";
  }
}

// The triangles merged back into polygons of up to `most` corners: a
// polygon (a, b, c, ...) grows by the neighbour (a, x, y) across its closing
// edge x -> a, so its fan triangulation (what the reader does) gives back
// the very triangles. Most become quads and pentagons or hexagons.
std::vector<std::vector<int>> fans(const Triangles& t, size_t most) {
  std::map<std::pair<int, int>, int> by_edge;  // directed edge -> triangle
  for (Eigen::Index k = 0; k < t.rows(); ++k)
    for (int c = 0; c < 3; ++c) by_edge[{t(k, c), t(k, (c + 1) % 3)}] = static_cast<int>(k);
  std::vector<char> used(static_cast<size_t>(t.rows()), 0);
  std::vector<std::vector<int>> out;
  for (Eigen::Index k = 0; k < t.rows(); ++k) {
    if (used[k]) continue;
    used[k] = 1;
    std::vector<int> p = {t(k, 0), t(k, 1), t(k, 2)};
    while (p.size() < most) {
      const auto it = by_edge.find({p.front(), p.back()});  // the neighbour has a -> x
      if (it == by_edge.end() || used[it->second]) break;
      const int n = it->second;
      int c = 0;
      while (t(n, c) != p.front()) ++c;
      const int y = t(n, (c + 2) % 3);
      if (std::find(p.begin(), p.end(), y) != p.end()) break;
      used[n] = 1;
      p.push_back(y);
    }
    out.push_back(std::move(p));
  }
  return out;
}

// A binary PPM (stb_image reads it) of w x h texels of one colour.
void write_ppm(const std::filesystem::path& path, int w, int h, unsigned char r, unsigned char g, unsigned char b) {
  std::ofstream out(path, std::ios::binary);
  out << "P6\n" << w << " " << h << "\n255\n";
  for (int i = 0; i < w * h; ++i) out << r << g << b;
}

// Torus about the z axis: n segments around, m around the tube.
Mesh torus(double major, double minor, int n, int m) {
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, w = 2 * M_PI * j / m;
      v.emplace_back((major + minor * std::cos(w)) * std::cos(u), (major + minor * std::cos(w)) * std::sin(u),
                     minor * std::sin(w));
    }
  auto at = [&](int i, int j) { return (i % n) * m + (j % m); };
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      f.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      f.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return make_mesh(v, f);
}

void add_vertex(Mesh& m, const Vec3& p) {
  m.vertices.conservativeResize(m.vertices.rows() + 1, 3);
  m.vertices.row(m.vertices.rows() - 1) = p.transpose();
}

// Appends triangles (no UVs or materials kept: those would no longer match).
void add_triangles(Mesh& m, const std::vector<Eigen::Vector3i>& t) {
  const Eigen::Index first = m.triangles.rows();
  m.triangles.conservativeResize(first + static_cast<Eigen::Index>(t.size()), 3);
  for (size_t k = 0; k < t.size(); ++k) m.triangles.row(first + static_cast<Eigen::Index>(k)) = t[k].transpose();
  m.corner_uvs.resize(0, 2);
  m.triangle_material.clear();
}

void keep_triangles(Mesh& m, const std::function<bool(Eigen::Index)>& keep) {
  Triangles kept(m.triangles.rows(), 3);
  Eigen::Index n = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    if (keep(t)) kept.row(n++) = m.triangles.row(t);
  m.triangles = kept.topRows(n);
  m.corner_uvs.resize(0, 2);
  m.triangle_material.clear();
}

Vec3 centroid(const Mesh& m, Eigen::Index t) {
  return (vertex(m, m.triangles(t, 0)) + vertex(m, m.triangles(t, 1)) + vertex(m, m.triangles(t, 2))) / 3;
}

// The scan's head frame, as the clean detection found it.
const HeadFrame& scan_frame() { return detect_as_in_file(kLee).analysis.frame; }

// Triangles on the back of the skull and the top of the head, away from
// every landmark: where the damage goes.
bool on_back(const Mesh& m, Eigen::Index t) {
  const HeadFrame& f = scan_frame();
  const Vec3 l = f.local(centroid(m, t)) / f.width;
  return l.z() < -0.75 && l.y() > 0.1;
}

// ---- what a case must give -------------------------------------------------

using Check = std::function<void(const Input&, const Detection&)>;

struct Expect {
  std::vector<std::string> words;  // refused: the InputError's message contains one of these
  Check check;                     // detected: what the landmarks must be
  std::string says;                // the outcome in words
};

Expect refused(std::vector<std::string> words) {
  std::string says = "InputError (";
  for (size_t i = 0; i < words.size(); ++i) says += (i ? " | " : "") + words[i];
  return {std::move(words), nullptr, says + ")"};
}

Expect detects(std::string says, Check check) { return {{}, std::move(check), std::move(says)}; }

// The scan's clean detections: shape only, and with its texture.
const Detection& clean() { return detect_as_in_file(kLee); }
const Detection& clean_textured() {
  static const Detection d = detect_landmarks(*scan(), {}, scan_textures());
  return d;
}

double iod(const Detection& d) {
  return (d.landmarks[Landmark::eye_outer_L].position - d.landmarks[Landmark::eye_outer_R].position).norm();
}

// Landmarks [0, count) found where `ref`'s are (p -> scale p + shift), each
// within `tolerance` IODs, and missing where they are missing. Returns the
// largest error in IODs.
double expect_same_landmarks(const Detection& d, const Detection& ref, double tolerance, int count = kGeometricCount,
                             double scale = 1.0, const Vec3& shift = Vec3::Zero()) {
  double worst = 0;
  for (int i = 0; i < count; ++i) {
    const Landmark l = static_cast<Landmark>(i);
    const LandmarkPoint &p = d.landmarks[l], &r = ref.landmarks[l];
    EXPECT_EQ(p.found, r.found) << landmark_name(l) << ": " << p.reason;
    if (!p.found || !r.found) continue;
    const double e = (p.position - (scale * r.position + shift)).norm() / (scale * iod(ref));
    worst = std::max(worst, e);
    EXPECT_LT(e, tolerance) << landmark_name(l) << " off by " << 100 * e << " % IOD";
  }
  return worst;
}

// The texture landmarks are missing, each saying why.
void expect_no_texture_landmarks(const Detection& d) {
  for (int i = kGeometricCount; i < kLandmarkCount; ++i) {
    const LandmarkPoint& p = d.landmarks.points[i];
    EXPECT_FALSE(p.found) << landmark_name(static_cast<Landmark>(i));
    EXPECT_FALSE(p.reason.empty()) << landmark_name(static_cast<Landmark>(i));
  }
}

// The scan's shape landmarks within `tolerance` IODs of the clean head's
// (scaled); no colour, so no texture landmarks.
Check like_clean(double tolerance, double scale = 1.0) {
  return [=](const Input&, const Detection& d) {
    const double worst = expect_same_landmarks(d, clean(), tolerance, kGeometricCount, scale);
    std::cout << "    worst landmark off by " << 100 * worst << " % IOD\n";
    expect_no_texture_landmarks(d);
  };
}

// For damage that changes the surface itself (parts added, triangles cut
// away) the landmarks move with it: the eyes, mouth corners and nose tip
// within the product's bar of 12 % IOD of the hand-marked reference, the ear
// roots within 15 % (as test_detect guards the clean head), or, when
// `ears_may_go`, missing with a reason. Prints how far they moved from the
// clean head's.
Check near_reference(bool ears_may_go = false) {
  return [=](const Input&, const Detection& d) {
    const Reference ref = load_reference(kLee);
    for (Landmark l : {Landmark::eye_outer_L, Landmark::eye_outer_R, Landmark::eye_inner_L, Landmark::eye_inner_R,
                       Landmark::mouth_corner_L, Landmark::mouth_corner_R, Landmark::nose_tip, Landmark::ear_root_L,
                       Landmark::ear_root_R}) {
      const LandmarkPoint& p = d.landmarks[l];
      const bool ear = l == Landmark::ear_root_L || l == Landmark::ear_root_R;
      if (!p.found) {
        EXPECT_TRUE(ear && ears_may_go) << landmark_name(l) << " missing: " << p.reason;
        EXPECT_FALSE(p.reason.empty()) << landmark_name(l);
        continue;
      }
      const double nme = (p.position - *ref[l]).norm() / ref.iod();
      EXPECT_LT(nme, ear ? 0.15 : 0.12) << landmark_name(l) << " off the reference by " << 100 * nme << " % IOD";
    }
    double moved = 0;
    for (int i = 0; i < kGeometricCount; ++i) {
      const LandmarkPoint &p = d.landmarks.points[i], &r = clean().landmarks.points[i];
      if (p.found && r.found) moved = std::max(moved, (p.position - r.position).norm() / iod(clean()));
      if (!p.found) {
        EXPECT_FALSE(p.reason.empty()) << landmark_name(static_cast<Landmark>(i));
      }
    }
    std::cout << "    moved from the clean head's by up to " << 100 * moved << " % IOD\n";
    expect_no_texture_landmarks(d);
  };
}

// The textured head's landmarks where the frame's surface samples differ
// (they follow the vertex numbering): shape landmarks within `tolerance`
// IODs of the clean head's, texture ones within the bars test_detect holds
// the textured scan to (lips 8 %, brows 15 % IOD of the reference).
Check textured_near_reference(double tolerance) {
  return [=](const Input&, const Detection& d) {
    EXPECT_EQ(d.colours.source, "texture");
    const double worst = expect_same_landmarks(d, clean_textured(), tolerance);
    double texture = 0;
    expect_texture_landmarks_near(d, load_reference(kLee), &texture);
    std::cout << "    shape landmarks off by up to " << 100 * worst << " % IOD; texture ones up to " << 100 * texture
              << " % IOD off the reference\n";
  };
}

// All 21 within `tolerance` IODs of the textured clean head's.
Check like_clean_textured(double tolerance) {
  return [=](const Input&, const Detection& d) {
    EXPECT_EQ(d.colours.source, "texture");
    const double worst = expect_same_landmarks(d, clean_textured(), tolerance, kLandmarkCount);
    std::cout << "    worst landmark off by " << 100 * worst << " % IOD\n";
  };
}

// Shape landmarks as the clean head's, and loading the images said `problem`.
Check warned_then_like_clean(const std::string& problem, double tolerance) {
  return [=](const Input& in, const Detection& d) {
    ASSERT_EQ(in.problems.size(), 1u);
    EXPECT_NE(in.problems[0].find(problem), std::string::npos) << in.problems[0];
    EXPECT_EQ(in.problems[0].find('\n'), std::string::npos) << in.problems[0];
    std::cout << "    warning: " << in.problems[0] << "\n";
    like_clean(tolerance)(in, d);
  };
}

// ---- the table ---------------------------------------------------------------

struct Case {
  std::string name;
  std::function<Input()> make;
  Expect expect;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// Issue 6's list at the C++ level. Not here: the Blender monkey (in the
// blender -b table, blender_tests/test_bad_input.py), a whole body with a
// head on top (no such mesh in ../shared), and the 5-million-vertex head and
// a 16k texture, too slow and too big for unit tests (measured by hand with
// facerig detect).
const std::vector<Case>& cases() {
  static const std::vector<Case> table = {
      // Nothing to work with.
      {"empty_mesh", [] { return of_mesh(Mesh{}); }, refused({"no vertices"})},
      {"only_points",
       [] {
         Mesh m;
         m.vertices = Points::Random(10, 3);
         return of_mesh(m);
       },
       refused({"no faces"})},
      {"only_edges_obj",  // OBJ "l" lines: edges are not faces
       [] {
         TempDir dir;
         std::ofstream(dir.path() / "edges.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\nl 3 1\n";
         return read_back(dir.path() / "edges.obj");
       },
       refused({"no faces"})},
      {"empty_obj_file",
       [] {
         TempDir dir;
         std::ofstream(dir.path() / "empty.obj") << "# nothing\n";
         return read_back(dir.path() / "empty.obj");
       },
       refused({"no vertices", "not a readable"})},
      {"missing_obj_file",
       [] {
         TempDir dir;
         return read_back(dir.path() / "nowhere.obj");
       },
       refused({"cannot open"})},
      {"single_triangle", [] { return of_mesh(make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}})); },
       refused({"too small"})},
      {"tiny_cube_8_vertices", [] { return of_mesh(cube(1.0, 1)); }, refused({"too small"})},

      // Broken arrays.
      {"nan_coordinate",
       [] {
         Mesh m = icosphere(1.0, 2);
         m.vertices(17, 1) = std::numeric_limits<double>::quiet_NaN();
         return of_mesh(m);
       },
       refused({"vertex 17 has a non-finite"})},
      {"infinite_coordinate",
       [] {
         Mesh m = icosphere(1.0, 2);
         m.vertices(17, 1) = -std::numeric_limits<double>::infinity();
         return of_mesh(m);
       },
       refused({"vertex 17 has a non-finite"})},
      {"index_past_the_end",
       [] {
         Mesh m = icosphere(1.0, 2);
         m.triangles(5, 2) = static_cast<int>(m.vertices.rows());
         return of_mesh(m);
       },
       refused({"outside"})},
      {"negative_index",
       [] {
         Mesh m = icosphere(1.0, 2);
         m.triangles(5, 2) = -1;
         return of_mesh(m);
       },
       refused({"outside"})},
      {"uvs_of_the_wrong_size",
       [] {
         Mesh m = icosphere(1.0, 1);
         m.corner_uvs = CornerUVs::Zero(5, 2);
         return of_mesh(m);
       },
       refused({"UV"})},
      {"materials_of_the_wrong_size",
       [] {
         Mesh m = icosphere(1.0, 1);
         m.triangle_material = {0, 0};
         return of_mesh(m);
       },
       refused({"material"})},

      // Not a face.
      {"dense_cube", [] { return of_mesh(cube(1.0, 16)); }, refused({"not look like a face"})},
      {"sphere", [] { return of_mesh(icosphere(1.0, 4)); }, refused({"not look like a face"})},
      {"torus", [] { return of_mesh(torus(1.0, 0.35, 96, 32)); }, refused({"not look like a face", "no nose"})},
      {"flat_grid", [] { return of_mesh(flat_grid(30, 1.0)); }, refused({"no nose"})},

      // Far-away and huge coordinates.
      {"stray_vertex_at_1e30",  // a loose vertex no face uses
       [] { return scan_with([](Mesh& m) { add_vertex(m, Vec3::Constant(1e30)); }); },
       detects("the head's landmarks", like_clean(1e-9))},
      {"face_reaching_1e30",  // one more triangle of a ball, out to a vertex at 1e30
       [] {
         Mesh m = icosphere(1.0, 3);
         add_vertex(m, Vec3(1e30, 0, 0));
         add_triangles(m, {{m.triangles(0, 0), m.triangles(0, 1), static_cast<int>(m.vertices.rows() - 1)}});
         return of_mesh(m);
       },
       refused({"absurdly far"})},

      // Odd topology on the real head.
      {"degenerate_faces",  // every 20th edge gets a zero-area triangle on it, repeated index or collinear
       [] {
         return scan_with([](Mesh& m) {
           std::vector<Eigen::Vector3i> extra;
           for (Eigen::Index t = 0; t < m.triangles.rows(); t += 20) {
             const int a = m.triangles(t, 0), b = m.triangles(t, 1);
             add_vertex(m, 0.5 * (vertex(m, a) + vertex(m, b)));
             extra.push_back({a, a, b});
             extra.push_back({a, static_cast<int>(m.vertices.rows() - 1), b});
           }
           add_triangles(m, extra);
         });
       },
       detects("the clean head's landmarks", like_clean(1e-9))},
      {"duplicate_faces",  // every 10th triangle twice
       [] {
         return scan_with([](Mesh& m) {
           std::vector<Eigen::Vector3i> extra;
           for (Eigen::Index t = 0; t < m.triangles.rows(); t += 10) extra.push_back(m.triangles.row(t).transpose());
           add_triangles(m, extra);
         });
       },
       detects("the clean head's landmarks", like_clean(0.01))},
      {"duplicate_vertices",  // a triangle soup: every corner its own vertex, UVs kept
       [] {
         if (!scan()) return no_scan();
         Input in = of_mesh(*scan());
         Mesh& m = in.mesh;
         Points v(3 * m.triangles.rows(), 3);
         for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
           for (int c = 0; c < 3; ++c) {
             v.row(3 * t + c) = scan()->vertices.row(m.triangles(t, c));
             m.triangles(t, c) = static_cast<int>(3 * t + c);
           }
         m.vertices = v;
         in.textures = scan_textures();
         return in;
       },
       detects("21 landmarks: shape ones as the clean head's, texture ones near the reference",
               textured_near_reference(0.03))},
      {"non_manifold_edges",  // fins: a third triangle on edges of the back of the head
       [] {
         return scan_with([](Mesh& m) {
           std::vector<Eigen::Vector3i> extra;
           const Eigen::Index n = m.triangles.rows();
           for (Eigen::Index t = 0; t < n; t += 7) {
             if (!on_back(m, t)) continue;
             const int a = m.triangles(t, 0), b = m.triangles(t, 1);
             add_vertex(m, 0.5 * (vertex(m, a) + vertex(m, b)) - 0.02 * scan_frame().width * scan_frame().front);
             extra.push_back({a, b, static_cast<int>(m.vertices.rows() - 1)});
           }
           add_triangles(m, extra);
         });
       },
       detects("landmarks near the reference (the surface changed)", near_reference())},
      {"non_manifold_vertices",  // bow ties: a small tetrahedron hung from single vertices of the back
       [] {
         return scan_with([](Mesh& m) {
           std::vector<Eigen::Vector3i> extra;
           const Eigen::Index n = m.triangles.rows();
           const HeadFrame& f = scan_frame();
           const double s = 0.02 * f.width;
           for (Eigen::Index t = 0; t < n; t += 29) {
             if (!on_back(m, t)) continue;
             const int a = m.triangles(t, 0), b = static_cast<int>(m.vertices.rows());
             const Vec3 tip = vertex(m, a) - s * f.front;
             add_vertex(m, tip + s * f.left);
             add_vertex(m, tip - s * f.left);
             add_vertex(m, tip + s * f.up - 0.5 * s * f.front);
             extra.insert(extra.end(), {{a, b, b + 1}, {a, b + 1, b + 2}, {a, b + 2, b}, {b, b + 2, b + 1}});
           }
           add_triangles(m, extra);
         });
       },
       detects("landmarks near the reference (the surface changed)", near_reference())},
      {"holes_in_the_back",  // every 3rd triangle of the back of the head removed
       [] {
         return scan_with([](Mesh& m) {
           const Mesh before = m;
           keep_triangles(m, [&](Eigen::Index t) { return t % 3 != 0 || !on_back(before, t); });
         });
       },
       detects("landmarks near the reference (the surface changed)", near_reference())},
      {"open_back_face_mask",  // everything behind the ears removed: a mask with a big open rim
       [] {
         return scan_with([](Mesh& m) {
           const Mesh before = m;
           keep_triangles(m, [&](Eigen::Index t) {
             return scan_frame().local(centroid(before, t)).z() > -0.6 * scan_frame().width;
           });
         });
       },
       detects("landmarks near the reference; the ears missing with a reason (no surface behind them)", near_reference(true))},
      {"half_the_normals_flipped",  // every other triangle wound the other way
       [] {
         return scan_with([](Mesh& m) {
           for (Eigen::Index t = 0; t < m.triangles.rows(); t += 2) std::swap(m.triangles(t, 1), m.triangles(t, 2));
         });
       },
       detects("the clean head's landmarks", like_clean(1e-9))},
      {"all_normals_flipped",
       [] {
         return scan_with([](Mesh& m) {
           for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) std::swap(m.triangles(t, 1), m.triangles(t, 2));
         });
       },
       detects("the clean head's landmarks", like_clean(1e-9))},
      {"quads_and_ngons_obj",  // the scan's triangles merged into quads .. hexagons, read back
       [] {
         if (!scan()) return no_scan();
         TempDir dir;
         const std::vector<std::vector<int>> polygons = fans(scan()->triangles, 6);
         std::map<size_t, int> sizes;
         for (const auto& p : polygons) ++sizes[p.size()];
         std::cout << "    polygons by corners:";
         for (const auto& [corners, count] : sizes) std::cout << " " << corners << ": " << count;
         std::cout << "\n";
         EXPECT_GT(sizes[4], 0);
         EXPECT_GT(sizes[6], 0);
         write_obj(dir.path() / "polygons.obj", scan()->vertices, polygons);
         return read_back(dir.path() / "polygons.obj");
       },
       detects("the clean head's landmarks", like_clean(1e-9))},

      // Scale.
      {"tiny_scale_1e-4", [] { return scan_with([](Mesh& m) { m.vertices *= 1e-4; }); },
       detects("the clean head's landmarks, scaled", like_clean(1e-6, 1e-4))},
      {"huge_scale_1e4", [] { return scan_with([](Mesh& m) { m.vertices *= 1e4; }); },
       detects("the clean head's landmarks, scaled", like_clean(1e-6, 1e4))},

      // Two heads.
      {"two_heads_side_by_side",  // the scan and a copy 1.5 head widths to its left, not touching
       [] {
         if (!scan()) return no_scan();
         const Vec3 shift = 1.5 * scan_frame().width * scan_frame().left;
         return of_mesh(combine(*scan(), transformed(*scan(), Eigen::Matrix3d::Identity(), 1.0, shift)));
       },
       detects("one head's landmarks, all on the same head: the skin is the largest part, equal copies tie",
               [](const Input&, const Detection& d) {
                 const Eigen::Index n = scan()->vertices.rows();
                 const bool second = d.landmarks[Landmark::nose_tip].vertex >= n;
                 const Vec3 shift = second ? Vec3(1.5 * scan_frame().width * scan_frame().left) : Vec3::Zero();
                 const double worst = expect_same_landmarks(d, clean(), 1e-9, kGeometricCount, 1.0, shift);
                 std::cout << "    the " << (second ? "second" : "first") << " head's landmarks; worst off by "
                           << 100 * worst << " % IOD\n";
                 for (const LandmarkPoint& p : d.landmarks.points)
                   if (p.found) {
                     EXPECT_EQ(p.vertex >= n, second) << "landmarks on both heads";
                   }
               })},

      {"body_below_as_separate_parts",  // a torso larger than the head under it, and two arms, not touching
       [] {
         if (!scan()) return no_scan();
         const HeadFrame& f = scan_frame();
         // An ellipsoid with semi-axes (across, along up, along front) in head widths.
         auto limb = [&](const Vec3& centre, const Vec3& axes) {
           Mesh m = icosphere(1.0, 5);
           for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
             const Vec3 p = m.vertices.row(v).transpose();
             m.vertices.row(v) = (f.nose + f.width * (centre.x() * f.left + centre.y() * f.up + centre.z() * f.front +
                                                      axes.x() * p.x() * f.left + axes.y() * p.y() * f.up +
                                                      axes.z() * p.z() * f.front))
                                     .transpose();
           }
           return m;
         };
         Mesh body = combine(*scan(), limb({0, -3.2, -0.5}, {1.3, 2.3, 0.7}));
         body = combine(body, limb({1.9, -3.3, -0.5}, {0.35, 2.0, 0.35}));
         Input in = of_mesh(combine(body, limb({-1.9, -3.3, -0.5}, {0.35, 2.0, 0.35})));
         in.still_from = scan()->vertices.rows();
         return in;
       },
       detects("the head's landmarks (the torso, the largest part, has no face); the body never moves",
               like_clean(1e-9))},

      // Colour: UVs, images, files.
      {"textured_clean", [] {
         if (!scan()) return no_scan();
         Input in = of_mesh(*scan());
         in.textures = scan_textures();
         return in;
       },
       detects("all 21 landmarks", like_clean_textured(1e-9))},
      {"no_uvs_but_an_image",
       [] {
         if (!scan()) return no_scan();
         Input in = of_mesh(*scan());
         in.mesh.corner_uvs.resize(0, 2);
         in.textures = scan_textures();
         return in;
       },
       detects("shape landmarks; texture ones missing with a reason", like_clean(1e-9))},
      {"uvs_but_no_image", [] { return scan_with([](Mesh&) {}); },
       detects("shape landmarks; texture ones missing with a reason", like_clean(1e-9))},
      {"missing_image_file_obj",  // the MTL names a map_Kd that is not there
       [] {
         if (!scan()) return no_scan();
         TempDir dir;
         return read_back(scan_copy_with_mtl(dir.path(), "newmtl skin\nmap_Kd not_there.jpg\n"));
       },
       detects("a warning, then the shape landmarks", warned_then_like_clean("does not exist", 1e-9))},
      {"unreadable_image_file_obj",  // the image is not an image
       [] {
         if (!scan()) return no_scan();
         TempDir dir;
         std::ofstream(dir.path() / "garbage.jpg") << "this is not a JPEG";
         return read_back(scan_copy_with_mtl(dir.path(), "newmtl skin\nmap_Kd garbage.jpg\n"));
       },
       detects("a warning, then the shape landmarks", warned_then_like_clean("cannot read image", 1e-9))},
      {"missing_mtl_file_obj",
       [] {
         if (!scan()) return no_scan();
         TempDir dir;
         return read_back(scan_copy_with_mtl(dir.path(), ""));
       },
       detects("the shape landmarks", like_clean(1e-9))},
      {"image_1x1_obj",  // a one-texel image: one colour all over, nothing to tell lips or brows by
       [] {
         if (!scan()) return no_scan();
         TempDir dir;
         write_ppm(dir.path() / "one.ppm", 1, 1, 200, 150, 130);
         return read_back(scan_copy_with_mtl(dir.path(), "newmtl skin\nmap_Kd one.ppm\n"));
       },
       detects("shape landmarks; lips and brows missing with a reason",
               [](const Input& in, const Detection& d) {
                 EXPECT_TRUE(in.problems.empty());
                 EXPECT_EQ(d.colours.source, "texture");
                 const double worst = expect_same_landmarks(d, clean(), 0.01);
                 std::cout << "    worst landmark off by " << 100 * worst << " % IOD\n";
                 expect_no_texture_landmarks(d);
                 std::cout << "    lip_upper_center: " << d.landmarks[Landmark::lip_upper_center].reason << "\n";
               })},
      {"image_16384x16384",  // the photo enlarged 16 times: 768 MiB as the bytes the core keeps
       [] {
         if (!scan()) return no_scan();
         const Image& small = scan_textures().at(0).tiles.at(0).image;
         constexpr int k = 16;
         Image big;
         big.width = k * small.width;
         big.height = k * small.height;
         big.rgb.resize(static_cast<size_t>(big.width) * big.height * 3);
         // Each texel the photo's colour at its centre: sampled bilinearly,
         // the big image gives the photo's own colours back.
         for (int y = 0; y < big.height; ++y)
           for (int x = 0; x < big.width; ++x) {
             const Vec3 rgb = sample_bilinear(small, (x + 0.5) / big.width, 1.0 - (y + 0.5) / big.height);
             for (int c = 0; c < 3; ++c)
               big.rgb[(static_cast<size_t>(y) * big.width + x) * 3 + c] = static_cast<uint8_t>(std::lround(255 * rgb[c]));
           }
         Input in = of_mesh(*scan());
         in.textures.resize(1);
         in.textures[0].tiles.push_back({0, std::move(big)});
         return in;
       },
       detects("all 21 landmarks, as with the photo", like_clean_textured(0.001))},
  };
  return table;
}

// ---- running a case ----------------------------------------------------------

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ClearErrorOrCorrectResult) {
  const Case& c = GetParam();
  const Expect& expect = c.expect;
  std::cout << "  " << c.name << ": must give " << expect.says << "\n";
  Input in;
  std::optional<Detection> d;
  try {
    in = c.make();  // reading a file may refuse it already
    if (!in.skip.empty()) GTEST_SKIP() << in.skip;
    d = detect_landmarks(in.mesh, {}, in.textures);
  } catch (const InputError& e) {
    const std::string why = e.what();
    std::cout << "    InputError: " << why << "\n";
    EXPECT_FALSE(why.empty());
    EXPECT_EQ(why.find('\n'), std::string::npos) << "one line: " << why;
    if (expect.words.empty()) {
      ADD_FAILURE() << "refused: " << why;
      return;
    }
    bool said = false;
    for (const std::string& w : expect.words) said |= why.find(w) != std::string::npos;
    EXPECT_TRUE(said) << why;
    return;
  }
  if (!expect.words.empty()) {
    ADD_FAILURE() << "detected, but should have been refused";
    return;
  }
  expect.check(in, *d);

  // Downstream: the rig and one pose, finite, moving the face and not more.
  const FaceRig rig = build_face_rig(in.mesh, d->landmarks, d->analysis.frame);
  Pose pose;
  pose.contractions.assign(rig.muscles.fields.size(), 0.5);
  pose.jaw = 0.15;
  pose.blink_L = pose.blink_R = 0.5;
  const Points posed = evaluate(rig, in.mesh.vertices, pose);
  ASSERT_EQ(posed.rows(), in.mesh.vertices.rows());
  ASSERT_TRUE(posed.allFinite());
  const double moved = (posed - in.mesh.vertices).rowwise().norm().maxCoeff();
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 0.5 * d->analysis.frame.width);
  if (in.still_from >= 0) {
    const Eigen::Index rest = in.mesh.vertices.rows() - in.still_from;
    EXPECT_EQ((posed.bottomRows(rest) - in.mesh.vertices.bottomRows(rest)).cwiseAbs().maxCoeff(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.name;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace facerig
