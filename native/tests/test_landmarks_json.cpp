// The landmark JSON writer (format of ../shared/data/landmarks.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facerig/landmarks_json.hpp"
#include "test_heads.hpp"

namespace facerig {
namespace {

using namespace facerig::testing;
using nlohmann::json;

void expect_well_formed(const json& j, const Detection& d) {
  ASSERT_TRUE(j.contains("landmarks"));
  ASSERT_TRUE(j["landmarks"].is_object());
  EXPECT_EQ(j["landmarks"].size(), size_t(kLandmarkCount));
  for (int i = 0; i < kLandmarkCount; ++i) {
    const char* name = landmark_name(static_cast<Landmark>(i));
    const LandmarkPoint& p = d.landmarks.points[i];
    ASSERT_TRUE(j["landmarks"].contains(name)) << name;
    const json& v = j["landmarks"][name];
    if (p.found) {
      ASSERT_TRUE(v.is_object()) << name;
      ASSERT_EQ(v["xyz"].size(), 3u) << name;
      for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(v["xyz"][k].get<double>(), p.position[k]) << name;
      EXPECT_EQ(v["vertex"].get<int>(), p.vertex) << name;
      EXPECT_DOUBLE_EQ(v["confidence"].get<double>(), p.confidence) << name;
      EXPECT_FALSE(j["reasons"].contains(name)) << name;
    } else {
      EXPECT_TRUE(v.is_null()) << name;
      ASSERT_TRUE(j["reasons"].contains(name)) << name;
      EXPECT_EQ(j["reasons"][name].get<std::string>(), p.reason) << name;
      EXPECT_FALSE(j["reasons"][name].get<std::string>().empty()) << name;
    }
  }
}

TEST(LandmarksJson, SyntheticDetection) {
  Detection d;
  for (int i = 0; i < kLandmarkCount; ++i) {
    LandmarkPoint& p = d.landmarks.points[i];
    if (i % 3 == 0) {
      p.found = true;
      p.vertex = 100 + i;
      p.position = Vec3(i, -0.5 * i, 1e-3 * i);
      p.confidence = 0.25;
    } else {
      p.reason = "reason " + std::to_string(i) + " with \"quotes\" and \\ backslash";
    }
  }
  d.analysis.frame.up_from = "hint";
  d.analysis.frame.front_from = "detected";
  d.analysis.frame.width = 14.5;
  d.timings_ms = {{"topology", 1.5}, {"total", 3.0}};
  const std::string text = detection_to_json(d, "héad \"1\".obj", "cm");
  const json j = json::parse(text);  // throws (fails the test) when not valid JSON
  EXPECT_EQ(j["mesh"], "héad \"1\".obj");
  EXPECT_EQ(j["units"], "cm");
  expect_well_formed(j, d);
  EXPECT_EQ(j["frame"]["up_from"], "hint");
  EXPECT_DOUBLE_EQ(j["frame"]["width"].get<double>(), 14.5);
  EXPECT_EQ(j["frame"]["up"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["timings_ms"]["total"].get<double>(), 3.0);
}

TEST(LandmarksJson, AllMissing) {
  Detection d;
  for (auto& p : d.landmarks.points) p.reason = "nothing there";
  const json j = json::parse(detection_to_json(d, "x.obj", "m"));
  expect_well_formed(j, d);
  EXPECT_EQ(j["reasons"].size(), size_t(kLandmarkCount));
}

TEST(LandmarksJson, RealDetectionReadsBackAsTheReferenceFormat) {
  FACERIG_REQUIRE_HEAD(kLee);
  const Detection& d = detect_as_in_file(kLee);
  const json j = json::parse(detection_to_json(d, "lee_perry_smith.obj", "model units"));
  expect_well_formed(j, d);
  // The same shape as the reference file: every key of the reference is there.
  std::ifstream in(shared_data(kLee.landmarks));
  const json ref = json::parse(in);
  for (const auto& [name, value] : ref["landmarks"].items()) EXPECT_TRUE(j["landmarks"].contains(name)) << name;
  // The frame is written as detected.
  EXPECT_EQ(j["frame"]["front_from"], "detected");
  EXPECT_DOUBLE_EQ(j["frame"]["width"].get<double>(), d.analysis.frame.width);
}

}  // namespace
}  // namespace facerig
