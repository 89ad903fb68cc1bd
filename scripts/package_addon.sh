#!/usr/bin/env bash
# Packs the add-on for Blender's Preferences > Add-ons > Install: dist/facerig.zip
# holds one folder facerig/ with the add-on's Python files, the native module
# (facerig_native*.so, found first by native.py in the add-on's own folder)
# and the JSON data files in facerig/data/ (found there by data_files.py).
#
#   ./scripts/package_addon.sh
#
# Runs ./scripts/build.sh first only when no module has been built.
# Environment: FACERIG_BUILD_DIR (default: build, relative to the repo root).
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD_DIR="$(in_root "${FACERIG_BUILD_DIR:-build}")"
ADDON_DIR="$ROOT/addon/facerig"
DATA_DIR="$ROOT/native/data"
DATA_FILES=(presets.json arkit.json)
ZIP="$ROOT/dist/facerig.zip"
PYTHON=/usr/bin/python3   # for zipfile: the zip tool may not be installed

die() { echo "package: error: $*" >&2; exit 1; }

modules() { compgen -G "$BUILD_DIR/python/facerig_native*.so" || true; }

if [[ -z "$(modules)" ]]; then
  echo "package: no native module in $BUILD_DIR/python: building it"
  ./scripts/build.sh
fi
mapfile -t MODULES < <(modules)
[[ ${#MODULES[@]} -gt 0 ]] || die "no facerig_native*.so in $BUILD_DIR/python after ./scripts/build.sh; the zip would not work without it"
for f in "${DATA_FILES[@]}"; do
  [[ -f "$DATA_DIR/$f" ]] || die "data file $DATA_DIR/$f is missing"
done
[[ -x "$PYTHON" ]] || die "$PYTHON (used to write the zip) not found"

mkdir -p "$(dirname "$ZIP")"
# Arguments: zip path, then "source|name inside the zip" pairs.
entries=()
while IFS= read -r -d '' py; do
  entries+=("$py|facerig/${py#"$ADDON_DIR"/}")
done < <(find "$ADDON_DIR" -name __pycache__ -prune -o -name '*.py' -type f -print0)
for so in "${MODULES[@]}"; do
  entries+=("$so|facerig/$(basename "$so")")
  echo "package: module $so"
done
for f in "${DATA_FILES[@]}"; do
  entries+=("$DATA_DIR/$f|facerig/data/$f")
done

"$PYTHON" - "$ZIP" "${entries[@]}" <<'PY'
import os
import sys
import zipfile

# Sorted names and a fixed date: the same sources give the same zip bytes.
FIXED_DATE = (1980, 1, 1, 0, 0, 0)
zip_path, pairs = sys.argv[1], [a.split("|", 1) for a in sys.argv[2:]]
tmp = zip_path + ".tmp"   # never leave a half-written zip under the final name
with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
    for source, name in sorted(pairs, key=lambda p: p[1]):
        info = zipfile.ZipInfo(name, FIXED_DATE)
        info.compress_type = zipfile.ZIP_DEFLATED
        info.external_attr = (0o755 if name.endswith(".so") else 0o644) << 16
        with open(source, "rb") as f:
            z.writestr(info, f.read())
os.replace(tmp, zip_path)
PY

size="$(stat -c %s "$ZIP")"
echo "package: $ZIP ($size bytes, $((size / 1024)) KiB)"
