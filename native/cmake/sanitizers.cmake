# Instrumentation for the sanitizer and fuzz builds (scripts/sanitize.sh,
# scripts/fuzz.sh). It is set for the whole native/ directory, not per target:
# the static core, the tests, the CLI and the fuzz targets must all be built
# and linked with the same runtime, or the link fails on missing __asan_* symbols.
if(NOT FACERIG_SANITIZE AND NOT FACERIG_FUZZ)
  return()
endif()

# An ASan-built extension cannot be imported by Blender's (uninstrumented)
# Python unless the runtime is preloaded; refuse rather than build a module
# that fails at import.
if(FACERIG_PYTHON)
  message(FATAL_ERROR "FACERIG_SANITIZE and FACERIG_FUZZ build instrumented code that Blender's Python cannot "
                      "load: configure with -DFACERIG_PYTHON=OFF (scripts/sanitize.sh and scripts/fuzz.sh do)")
endif()

if(FACERIG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FACERIG_FUZZ needs clang (libFuzzer is part of clang), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a fresh build folder with "
                        "-DCMAKE_CXX_COMPILER=clang++ (Debian: apt-get install clang libclang-rt-14-dev, which "
                        "./scripts/setup.sh does).")
  endif()
  # clang without its runtime package compiles but cannot link -fsanitize=fuzzer: say so now.
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer,address,undefined)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=fuzzer,address,undefined)
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
  ]] FACERIG_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT FACERIG_HAVE_LIBFUZZER)
    message(FATAL_ERROR "clang cannot link -fsanitize=fuzzer,address,undefined: install the compiler-rt "
                        "runtime (Debian 12: apt-get install libclang-rt-14-dev, which ./scripts/setup.sh does)")
  endif()
endif()

# Any UB report stops the program (a test or fuzz run fails) instead of
# printing and carrying on. Frame pointers keep ASan's stacks readable at -O1.
set(FACERIG_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # gcc leaves this out of -fsanitize=undefined (clang includes it): a NaN or
  # huge coordinate turned into a grid cell or pixel index is exactly the bug
  # odd meshes cause.
  list(APPEND FACERIG_SANITIZER_FLAGS -fsanitize=float-cast-overflow)
  # gcc's ASan instrumentation makes this warning fire falsely inside
  # libstdc++ (std::regex, std::function); it would bury real warnings.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
add_compile_options(${FACERIG_SANITIZER_FLAGS})
add_link_options(${FACERIG_SANITIZER_FLAGS})
if(FACERIG_FUZZ)
  # Coverage for libFuzzer in all our code; only the fuzz targets link its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
