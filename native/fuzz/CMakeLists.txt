# libFuzzer targets (FACERIG_FUZZ, clang): the core is already instrumented
# by cmake/sanitizers.cmake; the targets add libFuzzer's main. scripts/fuzz.sh
# builds and runs them.
add_library(facerig_fuzz_arrays STATIC fuzz_arrays.cpp)
target_link_libraries(facerig_fuzz_arrays PUBLIC facerig_core)

foreach(target fuzz_obj_reader fuzz_detect fuzz_rig)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE facerig_fuzz_arrays)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Writes the binary seeds of native/fuzz/corpus (a plain program: own main).
add_executable(make_fuzz_corpus make_corpus.cpp)
target_link_libraries(make_fuzz_corpus PRIVATE facerig_fuzz_arrays)
target_include_directories(make_fuzz_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tests)
# (test_meshes.hpp names the source folder for its ../shared helper.)
target_compile_definitions(make_fuzz_corpus PRIVATE FACERIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
