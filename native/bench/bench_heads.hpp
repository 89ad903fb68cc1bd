#pragma once
// The heads of ../shared/data the benchmarks run on, read once per run.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "facerig/obj_reader.hpp"

namespace facerig {

inline const std::string kScan = "lee_perry_smith/lee_perry_smith.obj";
inline const std::string kIct = "ict_facekit/neutral.obj";

inline std::string shared_path(const std::string& relative) {
  return std::string(FACERIG_SOURCE_DIR) + "/../shared/data/" + relative;
}

// Read once per run; null when the file is not there.
inline const Mesh* load(const std::string& relative) {
  static std::map<std::string, std::unique_ptr<Mesh>> cache;
  auto it = cache.find(relative);
  if (it != cache.end()) return it->second.get();
  const std::string path = shared_path(relative);
  auto& slot = cache[relative];
  if (std::filesystem::exists(path)) slot = std::make_unique<Mesh>(read_obj(path));
  return slot.get();
}

inline bool require(benchmark::State& state, const Mesh* mesh, const std::string& relative) {
  if (mesh) return true;
  state.SkipWithError(("../shared not found: " + shared_path(relative)).c_str());
  return false;
}

}  // namespace facerig
