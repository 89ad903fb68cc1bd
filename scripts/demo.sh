#!/usr/bin/env bash
# The demo: builds (installing what is missing), generates the sample head,
# detects its landmarks with the CLI, scores them against the sample's
# reference and renders a picture of both, then rigs it with the CLI and
# checks what each expression does, and rigs it in Blender with the add-on
# (scripts/rig_demo.py): the .blend, the .glb and a rendered grid of the
# expressions posed through the Blender rig.
#
#   ./scripts/demo.sh            outputs in out/demo/
#
# Environment: FACERIG_BUILD_DIR (default: build), BLENDER (default: blender).
set -euo pipefail

source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
BUILD_DIR="$(in_root "${FACERIG_BUILD_DIR:-build}")"
export FACERIG_BUILD_DIR="$BUILD_DIR"
BLENDER="${BLENDER:-blender}"
SYSTEM_PYTHON=/usr/bin/python3
OUT=out/demo

./scripts/build.sh

if [[ ! -f scripts/make_sample_head.py ]]; then
  echo "demo: scripts/make_sample_head.py does not exist yet: nothing to run the demo on" >&2
  exit 1
fi

mkdir -p "$OUT"
echo
echo "demo: generating the sample head into $OUT/"
"$SYSTEM_PYTHON" scripts/make_sample_head.py "$OUT"

echo
echo "demo: detecting landmarks"
"$BUILD_DIR/bin/facerig" detect "$OUT/sample_head.obj" -o "$OUT/landmarks.json"
echo "demo: $OUT/landmarks.json written"

echo
echo "demo: detected vs the sample's reference landmarks"
"$SYSTEM_PYTHON" scripts/eval_landmarks.py "$OUT/landmarks.json" "$OUT/sample_head.landmarks.json" \
  --mesh "$OUT/sample_head.obj" --names all

echo
echo "demo: rendering $OUT/landmarks.png (Blender, Cycles; takes a while)"
"$BLENDER" -b --factory-startup --python-exit-code 1 --python scripts/render_landmarks.py -- \
  "$OUT/sample_head.obj" "$OUT/landmarks.json" "$OUT/landmarks.png" \
  --ref "$OUT/sample_head.landmarks.json" </dev/null >"$OUT/render.log" 2>&1 || {
    tail -n 30 "$OUT/render.log" >&2
    echo "demo: rendering failed (full log: $OUT/render.log)" >&2
    exit 1
  }

echo
echo "demo: building the rig"
"$BUILD_DIR/bin/facerig" rig "$OUT/sample_head.obj" -o "$OUT/rig.json"
echo "demo: $OUT/rig.json written"
"$BUILD_DIR/bin/facerig" pose "$OUT/sample_head.obj" --rig "$OUT/rig.json" --expression smile -o "$OUT/smile.obj"
echo "demo: $OUT/smile.obj written (the smile preset)"

echo
echo "demo: what each expression does (scripts/rig_checks.py)"
"$SYSTEM_PYTHON" scripts/rig_checks.py "$OUT/sample_head.obj" || true

echo
echo "demo: rigging the head in Blender (facerig.api.auto_rig), exporting it and rendering"
echo "      $OUT/expressions.png through the Blender rig (scripts/rig_demo.py; Cycles, takes a minute)"
FACERIG_NATIVE_DIR="$BUILD_DIR/python" \
  "$BLENDER" -b --factory-startup --python-exit-code 1 --python scripts/rig_demo.py -- \
  "$OUT/sample_head.obj" "$OUT" </dev/null >"$OUT/rig_demo.log" 2>&1 || {
    tail -n 30 "$OUT/rig_demo.log" >&2
    echo "demo: the Blender rig demo failed (full log: $OUT/rig_demo.log)" >&2
    exit 1
  }
grep '^rig_demo:' "$OUT/rig_demo.log" | grep -v ' rendered in ' || true

echo
echo "demo: outputs in $ROOT/$OUT/"
echo "  sample_head.obj, .mtl, sample_head_color.png   the generated head"
echo "  sample_head_labels.png                        where its lips and brows are painted (train-texture input)"
echo "  sample_head.landmarks.json                    its reference landmarks"
echo "  landmarks.json                                the detected landmarks"
echo "  landmarks.png                                 the render: detected (spheres), reference (white cubes)"
echo "  rig.json                                      the rig: muscles, jaw, eyelids (facerig rig)"
echo "  smile.obj                                     the head posed with the smile preset (facerig pose)"
echo "  sample_head_rig.blend                         the head rigged in Blender: controller, jaw armature, shape keys, camera, lights"
echo "  sample_head_rig.glb                           the rigged head as glTF: shape keys as morph targets, the jaw as a skin"
echo "  expressions.png                               a grid of expressions posed through the Blender rig's controller"
