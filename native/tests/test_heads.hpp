#pragma once
// The real heads of ../shared/data with their reference landmarks, loaded
// once per test run (several tests share one detection of each pose).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "facerig/landmarks.hpp"
#include "facerig/obj_reader.hpp"
#include "test_meshes.hpp"

namespace facerig::testing {

struct Reference {
  std::array<std::optional<Vec3>, kLandmarkCount> xyz;
  double iod() const {
    return (*xyz[static_cast<int>(Landmark::eye_outer_L)] - *xyz[static_cast<int>(Landmark::eye_outer_R)]).norm();
  }
  const std::optional<Vec3>& operator[](Landmark l) const { return xyz[static_cast<int>(l)]; }
};

struct Head {
  std::string name;      // for messages
  std::string obj;       // relative to ../shared/data
  std::string landmarks; // reference JSON, relative to ../shared/data ("" = none)
};

inline const Head kIct{"ICT neutral", "ict_facekit/neutral.obj", "ict_facekit/neutral.landmarks.json"};
inline const Head kLee{"Lee Perry-Smith", "lee_perry_smith/lee_perry_smith.obj",
                       "lee_perry_smith/lee_perry_smith.landmarks.json"};
inline const Head kMediaPipe{"MediaPipe canonical", "mediapipe_canonical/canonical_face_model.obj",
                             "mediapipe_canonical/canonical_face_model.landmarks.json"};
inline const Head kMakeHuman{"MakeHuman base head", "makehuman/makehuman_head.obj", ""};

// The mesh, read once; null when ../shared is not there.
inline std::shared_ptr<const Mesh> load_head(const Head& h) {
  static std::map<std::string, std::shared_ptr<const Mesh>> cache;
  auto it = cache.find(h.obj);
  if (it != cache.end()) return it->second;
  const std::string path = shared_data(h.obj);
  std::shared_ptr<const Mesh> m = path.empty() ? nullptr : std::make_shared<const Mesh>(read_obj(path));
  return cache[h.obj] = m;
}

// detect_landmarks of the head as in its file, computed once per test run.
inline const Detection& detect_as_in_file(const Head& h) {
  static std::map<std::string, std::unique_ptr<Detection>> cache;
  auto& slot = cache[h.obj];
  if (!slot) slot = std::make_unique<Detection>(detect_landmarks(*load_head(h)));
  return *slot;
}

inline Reference load_reference(const Head& h) {
  Reference r;
  std::ifstream in(shared_data(h.landmarks));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& [name, value] : j.at("landmarks").items()) {
    const auto l = landmark_from_name(name);
    if (!l) ADD_FAILURE() << h.landmarks << ": unknown landmark " << name;
    if (!l || value.is_null()) continue;
    const auto& x = value.at("xyz");
    r.xyz[static_cast<int>(*l)] = Vec3(x.at(0).get<double>(), x.at(1).get<double>(), x.at(2).get<double>());
  }
  return r;
}

// The bars the textured scan is held to: every texture landmark found,
// lips within 8 % and brows within 15 % IOD of the reference. The largest
// error goes to *worst when given.
inline void expect_texture_landmarks_near(const Detection& d, const Reference& ref, double* worst = nullptr) {
  for (int i = kGeometricCount; i < kLandmarkCount; ++i) {
    const Landmark l = static_cast<Landmark>(i);
    const LandmarkPoint& p = d.landmarks[l];
    ASSERT_TRUE(p.found) << landmark_name(l) << ": " << p.reason;
    const bool brow = i <= static_cast<int>(Landmark::brow_outer_R);
    const double nme = (p.position - *ref[l]).norm() / ref.iod();
    if (worst) *worst = std::max(*worst, nme);
    EXPECT_LT(nme, brow ? 0.15 : 0.08) << landmark_name(l) << " off the reference by " << 100 * nme << " % IOD";
  }
}

// Skips the calling test when the head's files are missing.
#define FACERIG_REQUIRE_HEAD(head)                                                                       \
  do {                                                                                                   \
    if (!::facerig::testing::load_head(head) ||                                                          \
        (!(head).landmarks.empty() && ::facerig::testing::shared_data((head).landmarks).empty()))        \
      GTEST_SKIP() << (head).name << ": ../shared not found (expected "                                  \
                   << FACERIG_SOURCE_DIR "/../shared/data/" << (head).obj << ")";                        \
  } while (0)

}  // namespace facerig::testing
