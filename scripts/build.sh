#!/usr/bin/env bash
# Builds the native core, the CLI, the tests and the Python module for the
# Python that Blender runs, into build/ (incremental, Release).
#
#   ./scripts/build.sh
#
# Environment: FACERIG_BUILD_DIR (default: build, relative to the repo root),
# FACERIG_JOBS (default: the number of cores), BLENDER (default: blender),
# FACERIG_CMAKE_ARGS (extra cmake configure arguments).
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD_DIR="$(in_root "${FACERIG_BUILD_DIR:-build}")"
BLENDER="${BLENDER:-blender}"

die() { echo "build: error: $*" >&2; exit 1; }

./scripts/setup.sh

command -v "$BLENDER" >/dev/null 2>&1 || die "Blender ('$BLENDER') not found on PATH"

# Ask Blender which Python it embeds. The marker line keeps Blender's own
# chatter out of the parse.
PY_EXPR='import sys, sysconfig
print("FACERIG_PYINFO", sys.version_info[0], sys.version_info[1],
      sysconfig.get_config_var("EXT_SUFFIX") or "", sysconfig.get_paths()["include"], sep="|")'
info_out="$("$BLENDER" -b --factory-startup --python-exit-code 1 --python-expr "$PY_EXPR" </dev/null 2>&1)" \
  || die "Blender failed to report its Python:
$info_out"
info_line="$(grep '^FACERIG_PYINFO|' <<<"$info_out" | head -n1 || true)"
[[ -n "$info_line" ]] || die "Blender did not report its Python version; its output was:
$info_out"
IFS='|' read -r _ PY_MAJOR PY_MINOR EXT_SUFFIX PY_INCLUDE <<<"$info_line"
BLENDER_PY="$PY_MAJOR.$PY_MINOR"
echo "build: Blender runs Python $BLENDER_PY (module suffix $EXT_SUFFIX, headers $PY_INCLUDE)"

# The interpreter to build against: the system one of the same version
# (Debian's Blender runs the system Python; whatever python3 is on PATH may
# be another one).
PY="/usr/bin/python$BLENDER_PY"
[[ -x "$PY" ]] || die "Blender runs Python $BLENDER_PY but $PY does not exist (install python$BLENDER_PY and python$BLENDER_PY-dev)"
py_check="$("$PY" -c 'import sys, sysconfig; print("%d.%d" % sys.version_info[:2]); print(sysconfig.get_paths()["include"])')" \
  || die "$PY does not run"
PY_VER="$(sed -n 1p <<<"$py_check")"
PY_INC="$(sed -n 2p <<<"$py_check")"
[[ "$PY_VER" == "$BLENDER_PY" ]] || die "$PY is Python $PY_VER, Blender runs $BLENDER_PY"
[[ -f "$PY_INC/Python.h" ]] || die "no Python.h in $PY_INC: install python$BLENDER_PY-dev"
[[ -f "$PY_INCLUDE/Python.h" ]] || echo "build: note: Blender's include folder $PY_INCLUDE has no Python.h; using $PY_INC"

echo "build: configuring $BUILD_DIR (Release, Python_EXECUTABLE=$PY)"
# shellcheck disable=SC2086  # FACERIG_CMAKE_ARGS: extra arguments, split on spaces
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE="$PY" \
  -DFACERIG_PYTHON=ON -DFACERIG_TESTS=ON -DFACERIG_BENCH=ON ${FACERIG_CMAKE_ARGS:-} || die "cmake configure failed (see above)"
echo "build: building with $JOBS jobs"
cmake --build "$BUILD_DIR" -j "$JOBS" || die "compilation failed (see above)"

MODULE="$BUILD_DIR/python/facerig_native$EXT_SUFFIX"
if [[ ! -f "$MODULE" ]]; then
  others=""
  for f in "$BUILD_DIR"/python/facerig_native*.so; do
    [[ -e "$f" ]] || continue
    tag="$(sed -n 's/.*\.cpython-\([0-9]\)\([0-9]*\)-.*/\1.\2/p' <<<"$(basename "$f")")"
    others+="  $f (Python ${tag:-unknown})"$'\n'
  done
  if [[ -n "$others" ]]; then
    die "Blender runs Python $BLENDER_PY but the module was built for another Python:
$others  Blender needs $(basename "$MODULE"). Remove $BUILD_DIR and run ./scripts/build.sh again."
  fi
  die "the build did not produce $MODULE"
fi
for f in "$BUILD_DIR"/python/facerig_native*.so; do
  [[ -e "$f" && "$f" != "$MODULE" ]] && echo "build: note: ignoring $f (for another Python)"
done

echo "build: module  $MODULE (Python $BLENDER_PY)"
echo "build: CLI     $BUILD_DIR/bin/facerig"
