#!/usr/bin/env bash
# The one test command: builds (installing what is missing), runs the C++
# tests (ctest) and the Blender tests, then prints one summary line
#   N passed, N failed, N skipped
# summing both suites. Exits non-zero when anything failed.
#
# Environment: FACERIG_BUILD_DIR (default: build), BLENDER (default: blender).
# Tests that need ../shared skip (and are counted as skipped) when it is absent.
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT" || exit 1
BUILD_DIR="${FACERIG_BUILD_DIR:-build}"
[[ "$BUILD_DIR" == /* ]] || BUILD_DIR="$ROOT/$BUILD_DIR"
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
ctest --test-dir "$BUILD_DIR" --output-on-failure --output-junit "$JUNIT" </dev/null
ctest_rc=$?
cpp_counts="$("$SYSTEM_PYTHON" - "$JUNIT" <<'PY'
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
read -r cpp_passed cpp_failed cpp_skipped cpp_parsed <<<"$cpp_counts"
if [[ "$cpp_parsed" != 1 ]]; then
  echo "test: ctest wrote no results (exit $ctest_rc)"
  cpp_failed=$((cpp_failed + 1))
elif [[ $ctest_rc -ne 0 && $cpp_failed -eq 0 ]]; then
  echo "test: ctest exited with $ctest_rc"
  cpp_failed=1
fi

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

passed=$((cpp_passed + py_passed))
failed=$((cpp_failed + py_failed))
skipped=$((cpp_skipped + py_skipped))
echo
echo "test: C++ $cpp_passed passed, $cpp_failed failed, $cpp_skipped skipped; Blender $py_passed passed, $py_failed failed, $py_skipped skipped (logs in $LOG_DIR)"
if [[ $skipped -gt 0 ]]; then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
[[ $failed -eq 0 ]]
