#!/usr/bin/env bash
# The one test command: builds (installing what is missing), runs the C++
# tests (ctest) and the Blender tests, then the C++ tests again under ASan
# and UBSan (scripts/sanitize.sh, build-asan/) and a short fuzz run of each
# libFuzzer target (scripts/fuzz.sh, build-fuzz/), and prints one summary line
#   N passed, N failed, N skipped
# summing all four (a sanitizer test case or a fuzz target counts as one test).
# Exits non-zero when anything failed.
#
# Environment: FACERIG_BUILD_DIR (default: build), BLENDER (default: blender),
# FACERIG_FUZZ_SECONDS (per fuzz target, default 20); sanitize.sh and fuzz.sh
# read their own (FACERIG_ASAN_DIR, FACERIG_FUZZ_DIR, ...).
# Tests that need ../shared skip (and are counted as skipped) when it is absent.
set -uo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD_DIR="$(in_root "${FACERIG_BUILD_DIR:-build}")"
export FACERIG_BUILD_DIR="$BUILD_DIR"
BLENDER="${BLENDER:-blender}"
SYSTEM_PYTHON=/usr/bin/python3

if ! ./scripts/build.sh; then
  echo "test: the build failed, no tests were run"
  echo "0 passed, 1 failed"
  exit 1
fi

[[ -d "$ROOT/../shared" ]] || echo "test: note: ../shared not found: tests that need the shared data will be skipped"

LOG_DIR="$BUILD_DIR/test-logs"
mkdir -p "$LOG_DIR"

# --- C++: ctest -------------------------------------------------------------
echo
echo "test: === C++ tests (ctest) ==="
JUNIT="$LOG_DIR/ctest.xml"
rm -f "$JUNIT"
# "passed failed skipped" of a ctest JUnit file; no results, or a non-zero
# exit with no failed case, count as one failure.
ctest_counts() {  # JUNIT_FILE EXIT_CODE
  local counts p f s parsed
  counts="$("$SYSTEM_PYTHON" - "$1" <<'PY'
import sys
import xml.etree.ElementTree as ET
try:
    root = ET.parse(sys.argv[1]).getroot()
except (OSError, ET.ParseError):
    print("0 0 0 0"); sys.exit()
suites = [root] if root.tag == "testsuite" else root.iter("testsuite")
passed = failed = skipped = 0
for case in (c for s in suites for c in s.iter("testcase")):
    status = case.get("status", "")
    if case.find("failure") is not None or case.find("error") is not None or status == "fail":
        failed += 1
    elif case.find("skipped") is not None or status in ("notrun", "disabled", "skipped"):
        skipped += 1
    else:
        passed += 1
print(passed, failed, skipped, 1)
PY
)"
  read -r p f s parsed <<<"$counts"
  if [[ "$parsed" != 1 ]]; then
    echo "test: ctest wrote no results to $1 (exit $2)" >&2
    f=$((f + 1))
  elif [[ $2 -ne 0 && $f -eq 0 ]]; then
    echo "test: ctest exited with $2" >&2
    f=1
  fi
  echo "$p $f $s"
}

ctest --test-dir "$BUILD_DIR" --output-on-failure --output-junit "$JUNIT" </dev/null
ctest_rc=$?
read -r cpp_passed cpp_failed cpp_skipped <<<"$(ctest_counts "$JUNIT" $ctest_rc)"

# --- Blender ----------------------------------------------------------------
echo
echo "test: === Blender tests (blender -b --python blender_tests/run.py) ==="
BLOG="$LOG_DIR/blender.log"
FACERIG_NATIVE_DIR="$BUILD_DIR/python" \
  "$BLENDER" -b --factory-startup --python-exit-code 1 --python blender_tests/run.py </dev/null 2>&1 | tee "$BLOG"
blender_rc=${PIPESTATUS[0]}
line="$(grep -E '^[0-9]+ passed, [0-9]+ failed, [0-9]+ skipped$' "$BLOG" | tail -n1)"
if [[ -n "$line" ]]; then
  read -r py_passed _ py_failed _ py_skipped _ <<<"${line//,/}"
else
  echo "test: the Blender tests printed no summary (exit $blender_rc): counted as one failure"
  py_passed=0 py_failed=0 py_skipped=0
fi
if [[ $blender_rc -ne 0 && $py_failed -eq 0 ]]; then
  [[ -z "$line" ]] || echo "test: Blender exited with $blender_rc"
  py_failed=1
fi

# --- C++ under ASan + UBSan -------------------------------------------------
t_sanitize=$SECONDS
echo
echo "test: === C++ tests under ASan and UBSan (scripts/sanitize.sh) ==="
ASAN_DIR="$(in_root "${FACERIG_ASAN_DIR:-build-asan}")"
FACERIG_ASAN_DIR="$ASAN_DIR" ./scripts/sanitize.sh </dev/null 2>&1 | tee "$LOG_DIR/sanitize.log"
san_rc=${PIPESTATUS[0]}
# (sanitize.sh removes the last results first: a failed build leaves none, one failure.)
read -r san_passed san_failed san_skipped <<<"$(ctest_counts "$ASAN_DIR/test-logs/ctest.xml" "$san_rc")"

# --- Fuzzing: a short run of each target ------------------------------------
t_fuzz=$SECONDS
echo
echo "test: === fuzz targets, ${FACERIG_FUZZ_SECONDS:-20} s each (scripts/fuzz.sh) ==="
FLOG="$LOG_DIR/fuzz.log"
./scripts/fuzz.sh "${FACERIG_FUZZ_SECONDS:-20}" </dev/null 2>&1 | tee "$FLOG"
fuzz_rc=${PIPESTATUS[0]}
line="$(grep -a -E '^fuzz: [0-9]+ passed, [0-9]+ failed$' "$FLOG" | tail -n1)"  # -a: a crash report quotes raw bytes
if [[ -n "$line" ]]; then
  read -r _ fuzz_passed _ fuzz_failed _ <<<"${line//,/}"
else
  echo "test: fuzz.sh printed no summary (exit $fuzz_rc): counted as one failure"
  fuzz_passed=0 fuzz_failed=1
fi
[[ $fuzz_rc -eq 0 || $fuzz_failed -gt 0 ]] || fuzz_failed=1

echo "test: the sanitizer suite took $((t_fuzz - t_sanitize)) s, the fuzz run $((SECONDS - t_fuzz)) s, all $SECONDS s"

passed=$((cpp_passed + py_passed + san_passed + fuzz_passed))
failed=$((cpp_failed + py_failed + san_failed + fuzz_failed))
skipped=$((cpp_skipped + py_skipped + san_skipped))
echo
echo "test: C++ $cpp_passed passed, $cpp_failed failed, $cpp_skipped skipped; Blender $py_passed passed, $py_failed failed, $py_skipped skipped; sanitizers $san_passed passed, $san_failed failed, $san_skipped skipped; fuzz $fuzz_passed passed, $fuzz_failed failed (logs in $LOG_DIR)"
if [[ $skipped -gt 0 ]]; then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
[[ $failed -eq 0 ]]
