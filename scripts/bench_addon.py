"""End-to-end benchmark of the Blender add-on against issue 5's targets.

Usage (headless):
  blender -b --factory-startup --python scripts/bench_addon.py --
      [--repeat N] [--heads NAME ...] [--seeds S ...] [--json OUT.json] [--profile]

Targets (issue 5):
  click to rig   <= 1 s on the 8.8k-vertex Lee Perry-Smith scan and <= 2 s on
                 the 26.7k-vertex ICT heads, shape key and driver creation included
  playback       >= 60 frames/s of depsgraph evaluation on the ICT heads

Heads (--heads picks some by name; default all):
  sample         the project's sample head (scripts/make_sample_head.py)
  scan           ../shared/data/lee_perry_smith/lee_perry_smith.obj
  ict_neutral    ../shared/data/ict_facekit/neutral.obj
  ict_<seed>     random textured ICT identities from ../shared/tools/ict_sample.py
                 (--seeds, default 7213 7241 7277: unseen heads)
Shared heads are skipped with a note when ../shared is absent.

Per head, in a fresh empty scene: import the OBJ (not timed); rig it once
("first": this mesh's first rig, its images and Blender's data cold), then N
more times (--repeat, default 5; each re-rig first removes the previous rig,
which is what a second click does) and report the median and minimum wall
time and the median of auto_rig's own timings_ms (detect, rig, blender). The
native module is loaded before the first head and its load time printed on
its own, so every head's "first" is comparable. After each rig the view layer
is updated (timed apart, "update"), as the UI does before it draws: without it
the next re-rig would find a rig Blender never evaluated.

Playback: an Action on the controller runs through the presets one after
another, each easing in over 12 frames and out over the next 12 while the
next one eases in, 240 frames in all. After one warm-up pass, N passes of
scene.frame_set(f) over frames 1..240 are timed; frames/s = 240 / pass time,
median over the passes. Untimed, the evaluated mesh at the smile and the
mouth_open peaks is compared with the rest frame, which proves the drivers
really move the mesh (shape keys and the jaw armature).

Prints the Blender version, the CPU, one table with PASS/FAIL per target
and exits 0 even when a target fails: this measures, the tests judge.
--json writes every measurement. --profile prints cProfile's top functions
of one extra (untimed) re-rig per head.
"""
import argparse
import contextlib
import cProfile
import io
import json
import os
import platform
import pstats
import statistics
import sys
import time
import unittest

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
for folder in (os.path.join(ROOT, "addon"), os.path.join(ROOT, "blender_tests")):
    if folder not in sys.path:
        sys.path.insert(0, folder)

import facerig  # noqa: E402
from facerig import api, native  # noqa: E402
import helpers  # noqa: E402  (the tests' head import and generation, so the benchmark sees the same heads)

SCAN_TARGET_S, ICT_TARGET_S, ICT_TARGET_FPS = 1.0, 2.0, 60.0
DEFAULT_SEEDS = (7213, 7241, 7277)

# The playback: every preset once, in an order that alternates face regions
# (mouth, brows, eyes, speech) so consecutive cross-fades move different keys.
SEQUENCE = ("smile", "surprise", "anger", "mouth_open", "blink", "viseme_A", "viseme_E", "viseme_I",
            "viseme_O", "viseme_U", "viseme_MBP", "viseme_FV", "viseme_L", "viseme_TH", "fear", "sadness",
            "disgust", "confusion")
FRAMES, EASE = 240, 12
CHECKED_PRESETS = ("smile", "mouth_open")   # shape keys through drivers, and the jaw armature
MOVED_FRACTION = 1e-3                       # of the head's size: "the mesh changed"


# -- the heads ----------------------------------------------------------------

def head_sources(names, seeds):
    """[(name, obj path, kind)] for the wanted heads; kind is "scan", "ict" or "other"
    (which target applies). Missing ones are left out with a printed note."""
    wanted = names or ["sample", "scan", "ict_neutral"] + ["ict_%d" % s for s in seeds]
    found = []
    for name in wanted:
        try:
            path, kind = _head_path(name)
        except unittest.SkipTest as skip:       # helpers' way of saying "../shared is not here"
            print("note: %s skipped: %s" % (name, skip))
            continue
        found.append((name, path, kind))
    return found


def _head_path(name):
    if name == "sample":
        return helpers.sample_head()[0], "other"
    if name == "scan":
        return helpers.shared_path("data", "lee_perry_smith", "lee_perry_smith.obj"), "scan"
    if name == "ict_neutral":
        return helpers.shared_path("data", "ict_facekit", "neutral.obj"), "ict"
    if name.startswith("ict_") and name[4:].isdigit():
        return helpers.ict_heads([int(name[4:])])[0][0], "ict"
    raise SystemExit("unknown head '%s': sample, scan, ict_neutral or ict_<seed>" % name)


@contextlib.contextmanager
def quiet_stdout():
    """Silences C-level stdout too (the OBJ importer's and the file reader's progress lines)."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)


def load_head(path):
    """A fresh empty scene holding just this head (so heads do not slow each other down)."""
    with quiet_stdout():
        bpy.ops.wm.read_factory_settings(use_empty=True)
        facerig.register()
        return helpers.import_obj(path)


# -- click to rig ---------------------------------------------------------------

def timed_rig(head):
    """(wall s, summary timings_ms, update s) of one auto_rig and the view layer update after it."""
    t0 = time.perf_counter()
    summary = api.auto_rig(head)
    t1 = time.perf_counter()
    bpy.context.view_layer.update()
    return t1 - t0, summary, time.perf_counter() - t1


def bench_rig(head, repeat):
    """The first rig of this mesh, then `repeat` re-rigs (each removes the last rig first)."""
    first_s, summary, first_update_s = timed_rig(head)
    runs = [timed_rig(head) for _ in range(repeat)]
    walls = [r[0] for r in runs]
    stages = {k: statistics.median(r[1]["timings_ms"].get(k, 0.0) for r in runs)
              for k in ("detect", "rig", "blender", "total")}
    return {"first_s": first_s, "first_update_s": first_update_s, "runs_s": walls,
            "median_s": statistics.median(walls), "min_s": min(walls),
            "update_s": statistics.median(r[2] for r in runs), "timings_ms": stages,
            "first_timings_ms": summary["timings_ms"], "notes": runs[-1][1]["notes"]}


def profile_rig(head, top=15):
    """cProfile's top functions (cumulative) of one re-rig, as text."""
    profiler = cProfile.Profile()
    profiler.runcall(api.auto_rig, head)
    out = io.StringIO()
    pstats.Stats(profiler, stream=out).sort_stats("cumulative").print_stats(top)
    return out.getvalue()


def rig_counts(head):
    """(shape keys on the mesh including Basis, drivers the rig made)."""
    key = head.data.shape_keys
    drivers = 0
    for block in [key] + list(bpy.data.objects):    # the Key's drivers and the jaw bone's
        anim = block.animation_data if block is not None else None
        drivers += len(anim.drivers) if anim is not None else 0
    return (len(key.key_blocks) if key else 0), drivers


# -- playback -------------------------------------------------------------------

def schedule(presets):
    """[(preset, start, peak, end)]: preset k starts at 1 + 12 k, peaks 12 frames
    later and is gone 12 after that, so neighbours cross-fade."""
    order = [p for p in SEQUENCE if p in presets] + [p for p in presets if p not in SEQUENCE]
    slots = []
    for k, preset in enumerate(order):
        start = 1 + EASE * k
        if start + 2 * EASE > FRAMES:
            break
        slots.append((preset, start, start + EASE, start + 2 * EASE))
    return slots


def make_sequence_action(control, slots):
    """The Action on the controller: Bezier keys 0 -> 1 -> 0 per slot (auto-clamped
    handles, so each preset eases in and out)."""
    action = bpy.data.actions.new("FaceRigBench_sequence")
    for preset, start, peak, end in slots:
        curve = action.fcurves.new('["%s"]' % preset)
        for frame, value in ((start, 0.0), (peak, 1.0), (end, 0.0)):
            curve.keyframe_points.insert(frame, value, options={'FAST'}).interpolation = 'BEZIER'
        curve.update()
    control.animation_data_create()
    control.animation_data.action = action
    return action


def evaluated_positions(head):
    """The head's evaluated vertices as frame_set left them: the view layer's
    depsgraph as it is (evaluated_depsgraph_get would evaluate what frame_set
    skipped, and so hide it)."""
    depsgraph = bpy.context.view_layer.depsgraph
    evaluated = head.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        co = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
        mesh.vertices.foreach_get("co", co)
    finally:
        evaluated.to_mesh_clear()
    return co.reshape(-1, 3)


def mesh_moves(head, scene, slots):
    """{preset: max displacement / head size} at each checked preset's peak, against frame 1 (rest)."""
    scene.frame_set(1)
    rest = evaluated_positions(head)
    size = float(np.linalg.norm(np.ptp(rest, axis=0)))
    moved = {}
    for preset, _, peak, _ in slots:
        if preset in CHECKED_PRESETS:
            scene.frame_set(peak)
            moved[preset] = float(np.linalg.norm(evaluated_positions(head) - rest, axis=1).max()) / size
    return moved


def play_pass(scene):
    t0 = time.perf_counter()
    for f in range(1, FRAMES + 1):
        scene.frame_set(f)
    return time.perf_counter() - t0


def bench_playback(head, repeat):
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, FRAMES
    slots = schedule(api.rig_info(head)["controls"].get("preset", []))
    make_sequence_action(api.controller(head), slots)
    play_pass(scene)                               # warm-up: first evaluation of every key and driver
    passes = [play_pass(scene) for _ in range(repeat)]
    fps = [FRAMES / p for p in passes]
    return {"fps": statistics.median(fps), "fps_passes": fps, "presets": [s[0] for s in slots],
            "moved": mesh_moves(head, scene, slots)}


# -- the report -----------------------------------------------------------------

def verdicts(kind, rig, playback):
    """[(what, ok)] for the targets that apply to this head. A rig passes when
    both the first (cold) and the median re-rig are within the target."""
    moved = playback["moved"]
    checks = [("mesh moves", len(moved) == len(CHECKED_PRESETS) and min(moved.values()) > MOVED_FRACTION)]
    worst = max(rig["first_s"], rig["median_s"])
    if kind == "scan":
        checks.append(("rig<=%gs" % SCAN_TARGET_S, worst <= SCAN_TARGET_S))
    elif kind == "ict":
        checks.append(("rig<=%gs" % ICT_TARGET_S, worst <= ICT_TARGET_S))
        checks.append((">=%gfps" % ICT_TARGET_FPS, playback["fps"] >= ICT_TARGET_FPS))
    return checks


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def print_table(rows):
    header = ("head", "verts", "keys", "drivers", "first s", "median s", "min s", "detect", "rig", "blender",
              "update", "fps", "smile/jaw moved", "targets")
    lines = [header]
    for r in rows:
        rig, play = r["rig"], r["playback"]
        t = rig["timings_ms"]
        moved = "/".join("%.1f%%" % (100 * play["moved"][p]) if p in play["moved"] else "-"
                         for p in CHECKED_PRESETS)
        targets = "  ".join("%s %s" % (what, "PASS" if ok else "FAIL") for what, ok in r["verdicts"])
        lines.append((r["head"], str(r["vertices"]), str(r["shape_keys"]), str(r["drivers"]),
                      "%.3f" % rig["first_s"], "%.3f" % rig["median_s"], "%.3f" % rig["min_s"],
                      "%.0f" % t["detect"], "%.0f" % t["rig"], "%.0f" % t["blender"],
                      "%.0f" % (1000 * rig["update_s"]), "%.1f" % play["fps"], moved, targets))
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    for k, line in enumerate(lines):
        print("  ".join(cell.ljust(w) if i in (0, len(header) - 1) else cell.rjust(w)
                        for i, (cell, w) in enumerate(zip(line, widths))).rstrip())
        if k == 0:
            print("-" * (sum(widths) + 2 * (len(widths) - 1)))
    print("detect/rig/blender/update: ms, medians over the re-rigs (detect includes removing the previous "
          "rig); moved: largest vertex displacement at the preset's peak, % of the head's size")


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="bench_addon.py", description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5, help="re-rigs and timed playback passes per head")
    ap.add_argument("--heads", nargs="+", help="sample, scan, ict_neutral, ict_<seed> (default: all)")
    ap.add_argument("--seeds", type=int, nargs="+", default=list(DEFAULT_SEEDS),
                    help="ICT identities for the default head list")
    ap.add_argument("--json", help="write every measurement here")
    ap.add_argument("--profile", action="store_true", help="cProfile one extra re-rig per head")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")
    return args


def main():
    args = parse_args()
    system = {"blender": bpy.app.version_string, "cpu": cpu_model(), "cores": os.cpu_count(),
              "load_average": os.getloadavg()}
    print("Blender %s, CPU %s (%d cores), load average %.2f %.2f %.2f"
          % (system["blender"], system["cpu"], system["cores"], *system["load_average"]))
    t0 = time.perf_counter()
    native.get()
    system["native_load_s"] = time.perf_counter() - t0
    print("native module load: %.0f ms (once per Blender session, paid by its first click)"
          % (1000 * system["native_load_s"]))

    rows = []
    for name, path, kind in head_sources(args.heads, args.seeds):
        print("%s: %s" % (name, path), flush=True)
        head = load_head(path)
        rig = bench_rig(head, args.repeat)
        if args.profile:
            print(profile_rig(head))
            bpy.context.view_layer.update()
        keys, drivers = rig_counts(head)
        playback = bench_playback(head, args.repeat)
        row = {"head": name, "path": path, "kind": kind, "vertices": len(head.data.vertices),
               "shape_keys": keys, "drivers": drivers, "rig": rig, "playback": playback}
        row["verdicts"] = verdicts(kind, rig, playback)
        print("  first %.3f s, median %.3f s, %.1f fps" % (rig["first_s"], rig["median_s"], playback["fps"]),
              flush=True)
        rows.append(row)

    print()
    if rows:
        print_table(rows)
    failed = [(r["head"], what) for r in rows for what, ok in r["verdicts"] if not ok]
    print("\nRESULT: %s" % ("all targets met" if not failed else
                            "FAILED " + ", ".join("%s (%s)" % f for f in failed)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"system": system, "repeat": args.repeat, "heads": rows}, f, indent=1)
        print("wrote %s" % args.json)


if __name__ == "__main__":
    main()
