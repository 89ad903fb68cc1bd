#!/usr/bin/env bash
# Builds the libFuzzer targets of native/fuzz (clang, ASan + UBSan) into
# build-fuzz/ and runs each for SECONDS (default 30) from its seeds, then
# prints one line per target and a summary line
#   fuzz: N passed, N failed
# Exits non-zero when a target crashed, hung, ran out of memory or did not build.
#
#   ./scripts/fuzz.sh [SECONDS] [TARGET...]
#   ./scripts/fuzz.sh 3600        the long run: an hour per target, one after another
#
# Targets run one after another, one process each. Under the sanitizers a
# detection costs a few hundred ms, so fuzz_detect tries some 4 inputs a
# second; fuzz_rig some 30, fuzz_obj_reader about 1000.
#
# Targets: fuzz_obj_reader (OBJ + MTL bytes), fuzz_detect (detection from raw
# arrays), fuzz_rig (rig from raw arrays and landmarks, one pose evaluated).
# Seeds: native/fuzz/corpus/<target>/ (in git, never written). What a run
# learns goes to build-fuzz/corpus/<target>/, so the next run starts from it.
# A crashing input is saved as build-fuzz/crashes/<target>/crash-<sha1>
# (also leak-, timeout-, oom-); replay it with build-fuzz/bin/<target> FILE.
#
# Environment: FACERIG_FUZZ_DIR (default: build-fuzz, relative to the repo
# root), FACERIG_JOBS (build jobs; default: the number of cores).
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD_DIR="$(in_root "${FACERIG_FUZZ_DIR:-build-fuzz}")"
SECONDS_PER_TARGET="${1:-30}"
shift $(($# > 0 ? 1 : 0))
TARGETS=("$@")
[[ ${#TARGETS[@]} -gt 0 ]] || TARGETS=(fuzz_obj_reader fuzz_detect fuzz_rig)

fail_build() {
  echo "fuzz: error: $*" >&2
  echo "fuzz: 0 passed, ${#TARGETS[@]} failed"
  exit 1
}

[[ "$SECONDS_PER_TARGET" =~ ^[0-9]+$ && "$SECONDS_PER_TARGET" -gt 0 ]] \
  || { echo "usage: $0 [SECONDS] [TARGET...]" >&2; exit 2; }
./scripts/setup.sh || fail_build "setup failed"
command -v clang++ >/dev/null 2>&1 || fail_build "clang++ not found (./scripts/setup.sh installs clang)"

echo "fuzz: configuring $BUILD_DIR (clang, libFuzzer + ASan + UBSan, -O1 -g)"
# CMAKE_CXX_COMPILER and the generator (Ninja: both cores busy, see
# sanitize.sh) only take on a fresh folder; sanitizers.cmake says so if the
# compiler is not clang.
generator=()
[[ -f "$BUILD_DIR/CMakeCache.txt" ]] || generator=(-G Ninja)
cmake "${generator[@]}" -S . -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DFACERIG_FUZZ=ON \
  -DFACERIG_PYTHON=OFF -DFACERIG_TESTS=OFF -DFACERIG_BENCH=OFF || fail_build "cmake configure failed (see above)"
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${TARGETS[@]}" || fail_build "compilation failed (see above)"

# Leaks are bugs too; any UB report aborts (the input is then saved).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
passed=0 failed=0
for target in "${TARGETS[@]}"; do
  seeds="$ROOT/native/fuzz/corpus/$target"
  corpus="$BUILD_DIR/corpus/$target"
  crashes="$BUILD_DIR/crashes/$target"
  log="$BUILD_DIR/logs/$target.log"
  mkdir -p "$corpus" "$crashes" "$(dirname "$log")"
  extra=()
  [[ "$target" == fuzz_obj_reader ]] && extra=(-dict="$ROOT/native/fuzz/obj.dict")
  echo "fuzz: $target for $SECONDS_PER_TARGET s (log $log)"
  # -timeout: one input taking 10 s is a hang (a seed head takes under 1 s);
  # -rss_limit_mb: libFuzzer's default, said out loud: memory is bounded.
  # The longest input is the longest seed's (libFuzzer's default -max_len).
  "$BUILD_DIR/bin/$target" "$corpus" "$seeds" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$crashes/" "${extra[@]}" </dev/null >"$log" 2>&1
  rc=$?
  stats="$(grep -a -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')"
  cov="$(grep -a -oE 'cov: [0-9]+' "$log" | tail -n1)"
  if [[ $rc -eq 0 ]]; then
    passed=$((passed + 1))
    echo "fuzz: $target passed: ${stats:-?} inputs, ${cov:-cov: ?}, corpus $(find "$corpus" -type f | wc -l) files"
  else
    failed=$((failed + 1))
    echo "fuzz: $target FAILED (exit $rc); the report:"
    # -a: the log quotes the input's bytes, which makes grep call it binary.
    grep -a -m1 -E -A40 '^==[0-9]+== ?ERROR|runtime error|^ALARM|out-of-memory|^fuzz_[a-z_]+: |Assertion' "$log" | head -n 60
    echo "fuzz: saved input: $(grep -a -oE "Test unit written to [^ ]+" "$log" | sed 's/Test unit written to //' | tr '\n' ' ')"
    echo "fuzz: replay with $BUILD_DIR/bin/$target <input>; turn it into a test in native/tests"
  fi
done
echo "fuzz: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
