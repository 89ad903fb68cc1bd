# ASan/UBSan/libFuzzer instrumentation, when FACERIG_SANITIZE or FACERIG_FUZZ asks for it.
include(cmake/sanitizers.cmake)

# The core: pure functions over plain structs, no Blender, no Python.
file(GLOB FACERIG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(facerig_core STATIC ${FACERIG_CORE_SOURCES})
target_include_directories(facerig_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(facerig_core PUBLIC Eigen3::Eigen PRIVATE OpenMeshCore nlohmann_json::nlohmann_json)
target_compile_options(facerig_core PRIVATE -Wall -Wextra)

add_executable(facerig cli/facerig.cpp)
target_link_libraries(facerig PRIVATE facerig_core nlohmann_json::nlohmann_json)
# The presets table that ships (pose --presets overrides it).
target_compile_definitions(facerig PRIVATE FACERIG_PRESETS_FILE="${CMAKE_CURRENT_SOURCE_DIR}/data/presets.json")

if(FACERIG_PYTHON)
  # scripts/build.sh passes the Python that Blender runs as Python_EXECUTABLE.
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(facerig_native python/module.cpp)
  target_link_libraries(facerig_native PRIVATE facerig_core nlohmann_json::nlohmann_json)
  set_target_properties(facerig_native PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
endif()

if(FACERIG_TESTS)
  find_package(GTest REQUIRED)
  file(GLOB FACERIG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(facerig_tests ${FACERIG_TEST_SOURCES})
  target_link_libraries(facerig_tests PRIVATE facerig_core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main
                                              OpenMeshCore OpenMeshTools)
  target_compile_definitions(facerig_tests PRIVATE
    FACERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FACERIG_BINARY_DIR="${CMAKE_BINARY_DIR}")
  include(GoogleTest)
  gtest_discover_tests(facerig_tests DISCOVERY_TIMEOUT 60)
endif()

if(FACERIG_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB FACERIG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(facerig_bench ${FACERIG_BENCH_SOURCES})
  target_link_libraries(facerig_bench PRIVATE facerig_core benchmark::benchmark)
  target_compile_definitions(facerig_bench PRIVATE FACERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(FACERIG_FUZZ)
  add_subdirectory(fuzz)
endif()
