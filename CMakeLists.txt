cmake_minimum_required(VERSION 3.18)
project(facerig VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(FACERIG_PYTHON "Build the pybind11 module (for the Python that Blender runs)" ON)
option(FACERIG_TESTS "Build the GoogleTest unit tests" ON)
option(FACERIG_BENCH "Build the Google Benchmark programs" ON)
option(FACERIG_SANITIZE "Build everything in native/ with ASan and UBSan (scripts/sanitize.sh)" OFF)
option(FACERIG_FUZZ "Build the libFuzzer targets of native/fuzz (clang; scripts/fuzz.sh)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

enable_testing()
add_subdirectory(native)
