// The colour space, the Gaussian texture models and their mixture, the
// model file, and texture lookups (bilinear, seams, materials, UDIM tiles).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "facerig/colour_model.hpp"
#include "facerig/gaussian_mixture.hpp"
#include "facerig/texture.hpp"
#include "facerig/texture_training.hpp"
#include "facerig/topology.hpp"
#include "facerig/vertex_colours.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {
namespace {

TEST(Colour, YccMatchesHandComputedValues) {
  // BT.601: Y = 0.299 R + 0.587 G + 0.114 B; C* = channel - Y.
  const Ycc red = to_ycc({1, 0, 0});
  EXPECT_NEAR(red.y, 0.299, 1e-12);
  EXPECT_NEAR(red.cr, 0.701, 1e-12);
  EXPECT_NEAR(red.cg, -0.299, 1e-12);
  EXPECT_NEAR(red.cb, -0.299, 1e-12);
  const Ycc c = to_ycc({0.2, 0.4, 0.6});  // Y = 0.0598 + 0.2348 + 0.0684
  EXPECT_NEAR(c.y, 0.363, 1e-12);
  EXPECT_NEAR(c.cr, -0.163, 1e-12);
  EXPECT_NEAR(c.cg, 0.037, 1e-12);
  EXPECT_NEAR(c.cb, 0.237, 1e-12);
  const Ycc grey = to_ycc({0.5, 0.5, 0.5});  // no chroma
  EXPECT_NEAR(grey.cr, 0, 1e-12);
  EXPECT_NEAR(grey.cb, 0, 1e-12);
  // The three differences are dependent, whatever the colour.
  EXPECT_NEAR(0.299 * c.cr + 0.587 * c.cg + 0.114 * c.cb, 0.0, 1e-12);
}

TEST(Colour, SkinRelativeColourPutsTheSkinAtOneAndIgnoresItsTone) {
  const Vec3 pale(0.9, 0.7, 0.6), dark(0.35, 0.22, 0.15);
  EXPECT_TRUE(skin_relative_colour(pale, pale).isApprox(Vec3(1, 0, 0), 1e-12));
  // Lips as the same fraction of each skin land on the same point.
  const Vec3 ratio(0.85, 0.58, 0.62);
  EXPECT_TRUE(skin_relative_colour(pale.cwiseProduct(ratio), pale)
                  .isApprox(skin_relative_colour(dark.cwiseProduct(ratio), dark), 1e-12));
}

TEST(Gaussian, DensityMatchesTheFormulaDirectly) {
  Gaussian3 g;
  g.mean = Vec3(0.2, -0.1, 0.4);
  g.covariance << 0.04, 0.01, 0.0, 0.01, 0.09, -0.02, 0.0, -0.02, 0.05;
  for (const Vec3& c : {Vec3(0.2, -0.1, 0.4), Vec3(0.5, 0.1, 0.2), Vec3(-0.3, 0.4, 1.0)}) {
    const Vec3 d = c - g.mean;
    const double direct = std::exp(-0.5 * d.dot(g.covariance.inverse() * d)) /
                          (std::pow(2 * M_PI, 1.5) * std::sqrt(g.covariance.determinant()));
    EXPECT_NEAR(g.density(c), direct, 1e-9 * direct);
  }
}

TEST(Gaussian, FitGivesTheMeanAndUnbiasedCovariance) {
  const std::vector<Vec3> s = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 2, 4}};
  const Gaussian3 g = fit_gaussian(s, 0.0);
  EXPECT_TRUE(g.mean.isApprox(Vec3(1, 1, 1)));
  EXPECT_NEAR(g.covariance(0, 0), 4.0 / 3.0, 1e-12);  // sum of squares 4 over n - 1 = 3
  EXPECT_NEAR(g.covariance(2, 2), 12.0 / 3.0, 1e-12);
  EXPECT_NEAR(g.covariance(0, 2), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(g.covariance(0, 1), 0.0, 1e-12);
  EXPECT_EQ(g.samples, 4);
  // A ridge makes identical samples a proper density.
  const Gaussian3 flat = fit_gaussian({Vec3::Ones(), Vec3::Ones()}, 0.01);
  EXPECT_TRUE(std::isfinite(flat.log_density(Vec3::Zero())));
  EXPECT_THROW(fit_gaussian({Vec3::Zero()}, 0.01), InputError);
}

TEST(Mixture, EmFindsTwoClustersFromAPoorStart) {
  std::vector<Vec3> s;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.01 * std::sin(i * 1.7), u = 0.01 * std::cos(i * 2.3);
    s.push_back(i < 150 ? Vec3(1 + t, u, 0) : Vec3(0.6 + u, 0.2 + t, -0.05));
  }
  Gaussian3 a, b;
  a.mean = Vec3(0.9, 0, 0);
  b.mean = Vec3(0.8, 0.1, 0);
  a.covariance = b.covariance = 0.05 * Eigen::Matrix3d::Identity();
  const Mixture m = fit_mixture(s, {{a, b}, {0.5, 0.5}}, 20, 1e-6, 0.01);
  EXPECT_LT((m.components[0].mean - Vec3(1, 0, 0)).norm(), 0.01);
  EXPECT_LT((m.components[1].mean - Vec3(0.6, 0.2, -0.05)).norm(), 0.01);
  EXPECT_NEAR(m.weights[0], 0.75, 0.01);
  EXPECT_GT(m.posteriors(Vec3(0.6, 0.2, -0.05))[1], 0.99);
}

TEST(TextureModels, JsonRoundTripsAndBadFilesAreRefused) {
  const TextureModels& d = default_texture_models();
  const TextureModels back = texture_models_from_json(texture_models_to_json(d));
  EXPECT_TRUE(back.lips.mean.isApprox(d.lips.mean));
  EXPECT_TRUE(back.brows.covariance.isApprox(d.brows.covariance));
  EXPECT_THROW(texture_models_from_json("not json"), InputError);
  EXPECT_THROW(texture_models_from_json("{\"format\": \"something else\"}"), InputError);
  EXPECT_THROW(texture_models_from_json("{\"format\": \"facerig-texture-models\", \"lips\": {}}"), InputError);
  // A covariance that is not positive definite is not a density.
  std::string bad = texture_models_to_json(d);
  const auto at = bad.find("\"covariance\"");
  bad.replace(bad.find('[', bad.find('[', at) + 1), 1, "[-");
  EXPECT_THROW(texture_models_from_json(bad), InputError);
}

Image solid(int w, int h, const Vec3& rgb) {
  Image im;
  im.width = w;
  im.height = h;
  auto byte = [](double c) { return static_cast<uint8_t>(std::lround(255 * c)); };
  for (int i = 0; i < w * h; ++i) im.rgb.insert(im.rgb.end(), {byte(rgb.x()), byte(rgb.y()), byte(rgb.z())});
  return im;
}

TEST(Texture, BilinearBlendsNeighbouringTexelsAndWraps) {
  Image im = solid(2, 1, Vec3::Zero());
  im.rgb[3] = im.rgb[4] = im.rgb[5] = 255;  // left texel black, right white
  EXPECT_NEAR(sample_bilinear(im, 0.25, 0.5).x(), 0.0, 1e-6);  // texel centres
  EXPECT_NEAR(sample_bilinear(im, 0.75, 0.5).x(), 1.0, 1e-6);
  EXPECT_NEAR(sample_bilinear(im, 0.5, 0.5).x(), 0.5, 1e-6);
  EXPECT_NEAR(sample_bilinear(im, 1.0, 0.5).x(), 0.5, 1e-6);  // the wrap blends both edges
  EXPECT_NEAR(sample_bilinear(im, 1.25, 0.5).x(), 0.0, 1e-6);
  // v = 1 is the image's top row.
  Image tall = solid(1, 2, Vec3::Zero());
  tall.rgb[0] = 255;  // top row red
  EXPECT_NEAR(sample_bilinear(tall, 0.5, 0.75).x(), 1.0, 1e-6);
  EXPECT_NEAR(sample_bilinear(tall, 0.5, 0.25).x(), 0.0, 1e-6);
}

TEST(Texture, UdimTilesAreChosenByTheUvsWholePart) {
  Texture t;
  t.tiles.push_back({1001, solid(4, 4, {1, 0, 0})});
  t.tiles.push_back({1002, solid(4, 4, {0, 1, 0})});
  t.tiles.push_back({1011, solid(4, 4, {0, 0, 1})});
  Vec3 c;
  ASSERT_TRUE(sample_texture(t, 0.5, 0.5, c));
  EXPECT_TRUE(c.isApprox(Vec3(1, 0, 0)));
  ASSERT_TRUE(sample_texture(t, 1.5, 0.5, c));
  EXPECT_TRUE(c.isApprox(Vec3(0, 1, 0)));
  ASSERT_TRUE(sample_texture(t, 0.5, 1.5, c));
  EXPECT_TRUE(c.isApprox(Vec3(0, 0, 1)));
  EXPECT_FALSE(sample_texture(t, 2.5, 0.5, c));  // no tile 1003
}

// Two triangles sharing the edge (1, 2); every triangle has its own corner UVs.
Mesh two_triangles() {
  Mesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 3, 2}});
  m.corner_uvs.resize(6, 2);
  return m;
}

TEST(VertexColours, AVertexOnAUvSeamGetsTheMeanOfBothSides) {
  // One image, left half black, right half white; the first triangle maps to
  // the left half, the second to the right: vertices 1 and 2 sit on a seam.
  Image im = solid(2, 1, Vec3::Zero());
  im.rgb[3] = im.rgb[4] = im.rgb[5] = 255;
  Mesh m = two_triangles();
  m.corner_uvs << 0.25, 0.5, 0.25, 0.5, 0.25, 0.5, 0.75, 0.5, 0.75, 0.5, 0.75, 0.5;
  m.triangle_material = {0, 0};
  m.materials = {{"skin", ""}};
  const Topology topo = build_topology(m, 1e-9);
  const VertexColours c = vertex_colours(m, topo, {Texture{{{0, im}}}});
  EXPECT_EQ(c.source, "texture");
  EXPECT_NEAR(c.rgb(0, 0), 0.0, 1e-6);
  EXPECT_NEAR(c.rgb(3, 0), 1.0, 1e-6);
  EXPECT_NEAR(c.rgb(1, 0), 0.5, 1e-6);
  EXPECT_NEAR(c.rgb(2, 0), 0.5, 1e-6);
}

TEST(VertexColours, EachMaterialUsesItsOwnImage) {
  Mesh m = two_triangles();
  m.corner_uvs.setConstant(0.5);
  m.triangle_material = {0, 1};
  m.materials = {{"red", ""}, {"blue", ""}};
  const Topology topo = build_topology(m, 1e-9);
  const VertexColours c = vertex_colours(m, topo, {Texture{{{0, solid(2, 2, {1, 0, 0})}}},
                                                   Texture{{{0, solid(2, 2, {0, 0, 1})}}}});
  EXPECT_TRUE(c.rgb.row(0).isApprox(Eigen::RowVector3d(1, 0, 0)));
  EXPECT_TRUE(c.rgb.row(3).isApprox(Eigen::RowVector3d(0, 0, 1)));
  EXPECT_TRUE(c.rgb.row(1).isApprox(Eigen::RowVector3d(0.5, 0, 0.5)));  // shared by both
}

TEST(VertexColours, VertexColoursStandInAndNoColourSaysWhy) {
  Mesh m = two_triangles();
  m.corner_uvs.resize(0, 2);
  const Topology topo = build_topology(m, 1e-9);
  const VertexColours none = vertex_colours(m, topo, {});
  EXPECT_FALSE(none.any());
  EXPECT_NE(none.missing_reason.find("no UVs"), std::string::npos);
  m.vertex_colours = Points::Constant(4, 3, 0.25);
  const VertexColours painted = vertex_colours(m, topo, {});
  EXPECT_EQ(painted.source, "vertex colours");
  EXPECT_NEAR(painted.rgb(2, 1), 0.25, 1e-12);
  // UVs but no image.
  Mesh uv = two_triangles();
  uv.triangle_material = {0, 0};
  uv.materials = {{"skin", "missing.png"}};
  const VertexColours no_image = vertex_colours(uv, topo, {Texture{}});
  EXPECT_FALSE(no_image.any());
  EXPECT_NE(no_image.missing_reason.find("no material"), std::string::npos);
}

TEST(TextureTraining, LabelsComeFromAMaskImageOrAVertexList) {
  // Mask: left half red (lips), right half green (brows); the first
  // triangle's UVs sit on the left, the second's on the right.
  Image mask = solid(2, 1, {1, 0, 0});
  mask.rgb[3] = 0;
  mask.rgb[4] = 255;
  Mesh m = two_triangles();
  m.corner_uvs << 0.25, 0.5, 0.25, 0.5, 0.25, 0.5, 0.75, 0.5, 0.75, 0.5, 0.75, 0.5;
  std::vector<char> lips, brows;
  labels_from_mask(m, {}, mask, lips, brows);
  EXPECT_EQ(lips, (std::vector<char>{1, 1, 1, 0}));
  EXPECT_EQ(brows, (std::vector<char>{0, 1, 1, 1}));
  // Triangles of an untextured material are not read.
  m.triangle_material = {0, 1};
  m.materials = {{"face", ""}, {"eyes", ""}};
  labels_from_mask(m, {Texture{{{0, mask}}}, Texture{}}, mask, lips, brows);
  EXPECT_EQ(brows, (std::vector<char>{0, 0, 0, 0}));
  labels_from_json("{\"lips\": [0, 2], \"brows\": [3]}", 4, lips, brows);
  EXPECT_EQ(lips, (std::vector<char>{1, 0, 1, 0}));
  EXPECT_EQ(brows, (std::vector<char>{0, 0, 0, 1}));
  EXPECT_THROW(labels_from_json("{\"lips\": [4]}", 4, lips, brows), InputError);
  EXPECT_THROW(labels_from_json("[1, 2]", 4, lips, brows), InputError);
  Mesh no_uvs = two_triangles();
  no_uvs.corner_uvs.resize(0, 2);
  EXPECT_THROW(labels_from_mask(no_uvs, {}, mask, lips, brows), InputError);
}

TEST(Texture, MissingImagesAreReportedNotFatal) {
  Mesh m = two_triangles();
  m.materials = {{"skin", "/nonexistent/face.png"}, {"tiles", "/nonexistent/face.<UDIM>.png"}, {"plain", ""}};
  std::vector<std::string> problems;
  const std::vector<Texture> t = load_material_textures(m, &problems);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_TRUE(t[0].empty() && t[1].empty() && t[2].empty());
  EXPECT_EQ(problems.size(), 2u);
  EXPECT_THROW(load_image("/nonexistent/face.png"), InputError);
}

}  // namespace
}  // namespace facerig::testing

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace facerig::testing {
namespace {

void write_solid_png(const std::filesystem::path& path, unsigned char r, unsigned char g, unsigned char b) {
  const unsigned char px[12] = {r, g, b, r, g, b, r, g, b, r, g, b};
  ASSERT_TRUE(stbi_write_png(path.string().c_str(), 2, 2, 3, px, 6));
}

TEST(Texture, UdimTilesLoadByTokenOrNumberAndNamesWithNumbersStaySingle) {
  const auto dir = std::filesystem::temp_directory_path() / "facerig_udim_test";
  std::filesystem::create_directories(dir);
  write_solid_png(dir / "t.1001.png", 255, 0, 0);
  write_solid_png(dir / "t.1002.png", 0, 255, 0);
  write_solid_png(dir / "head_1000_0_face.png", 0, 0, 255);  // a name with a number, and a neighbour
  write_solid_png(dir / "head_1001_0_face.png", 255, 255, 0);
  Mesh m = two_triangles();
  m.materials = {{"a", (dir / "t.<UDIM>.png").string()},
                 {"b", (dir / "t.1001.png").string()},
                 {"c", (dir / "head_1000_0_face.png").string()}};
  std::vector<std::string> problems;
  const std::vector<Texture> t = load_material_textures(m, &problems);
  EXPECT_TRUE(problems.empty());
  for (int k : {0, 1}) {
    ASSERT_EQ(t[k].tiles.size(), 2u) << k;
    EXPECT_EQ(t[k].tiles[0].udim, 1001);
    EXPECT_EQ(t[k].tiles[1].udim, 1002);
  }
  ASSERT_EQ(t[2].tiles.size(), 1u);
  EXPECT_EQ(t[2].tiles[0].udim, 0);
  Vec3 c;
  ASSERT_TRUE(sample_texture(t[2], 0.5, 0.5, c));
  EXPECT_TRUE(c.isApprox(Vec3(0, 0, 1)));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace facerig::testing
