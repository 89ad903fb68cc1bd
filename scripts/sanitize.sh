#!/usr/bin/env bash
# Builds the C++ unit tests with AddressSanitizer and UndefinedBehaviorSanitizer
# (gcc, -O1 -g: fast enough to run the whole suite, readable stacks) into
# build-asan/ and runs them with ctest. Any sanitizer report fails its test.
#
#   ./scripts/sanitize.sh
#
# Environment: FACERIG_ASAN_DIR (default: build-asan, relative to the repo
# root), FACERIG_JOBS (default: the number of cores; builds and runs tests in
# parallel), FACERIG_SANITIZE_FILTER (a ctest -R regex to run a subset;
# default: every test). ASAN_OPTIONS / UBSAN_OPTIONS override the defaults below.
# JUnit results: $FACERIG_ASAN_DIR/test-logs/ctest.xml (scripts/test.sh counts them).
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD_DIR="$(in_root "${FACERIG_ASAN_DIR:-build-asan}")"
JUNIT="$BUILD_DIR/test-logs/ctest.xml"

die() { echo "sanitize: error: $*" >&2; exit 1; }

./scripts/setup.sh || die "setup failed"
rm -f "$JUNIT"  # a failed build must not leave the last run's results to be counted

# Ninja for a fresh folder: it keeps both cores busy where make waits for the
# whole core library before it starts on the tests (from clean on 2 cores,
# measured: about 9 minutes instead of 14). A configured folder keeps its generator.
generator=()
[[ -f "$BUILD_DIR/CMakeCache.txt" ]] || generator=(-G Ninja)
echo "sanitize: configuring $BUILD_DIR (ASan + UBSan, -O1 -g)"
cmake "${generator[@]}" -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DFACERIG_SANITIZE=ON -DFACERIG_PYTHON=OFF -DFACERIG_BENCH=OFF -DFACERIG_TESTS=ON \
  || die "cmake configure failed (see above)"
echo "sanitize: building the tests with $JOBS jobs"
cmake --build "$BUILD_DIR" -j "$JOBS" --target facerig_tests || die "compilation failed (see above)"

# Leaks count too; a use after return is only found with the fake stack.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
filter=()
if [[ -n "${FACERIG_SANITIZE_FILTER:-}" ]]; then
  filter=(-R "$FACERIG_SANITIZE_FILTER")
  echo "sanitize: running the tests matching '$FACERIG_SANITIZE_FILTER'"
fi
mkdir -p "$(dirname "$JUNIT")"
start=$SECONDS
ctest --test-dir "$BUILD_DIR" -j "$JOBS" --timeout 900 --output-on-failure --output-junit "$JUNIT" "${filter[@]}" </dev/null
rc=$?
echo "sanitize: ctest took $((SECONDS - start)) s (exit $rc); results in $JUNIT"
exit $rc
