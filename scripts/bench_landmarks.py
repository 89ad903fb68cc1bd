#!/usr/bin/env python3
"""Landmark detection benchmark: build a set of heads, run facerig, score it.

Usage:
  bench_landmarks.py [--facerig build/bin/facerig] [--shared ../shared]
                     [--out out/bench] [--ict-count 20] [--seed 1000]
                     [--names geometric|texture|all] [--timeout 300]
                     [--build-only]

The set (built into --out, cached: files that exist are not rebuilt):
  ict/          --ict-count random ICT FaceKit identities from
                shared/tools/ict_sample.py, seeds --seed, --seed+1, ...
                (painted texture; every fourth one --face-only)
  (in shared)   the Lee Perry-Smith scan and the MediaPipe canonical face,
                used where they are
  variants/     for each head above: <head>__tilt (Blender's +Z up, face
                looks -Y, plus a random tilt of up to 20 degrees about a
                random axis and a random offset), <head>__s0.01_<conv> and
                <head>__s100_<conv> (uniform scale, with +Z up/-Y front and
                +X front conventions alternating between heads). Only the
                OBJ's v/vn lines change; the MTL is rewritten beside it with
                texture paths that resolve; the reference landmarks move the
                same way and carry "head_axes" (see landmark_eval.py).
Each head is run through `facerig detect MESH -o PRED` (no hints), predictions
go to --out/pred/, and ONE table is printed: per landmark the mean and max
NME over all heads, the mean bounding-box measure, the missing count and the
mean NME per group (ict, ict-face-only, lps, mediapipe, transformed), then a
summary. Full per-head results: --out/results.json.

Defaults are relative to the repository root; paths you give, to the current
folder. No ../shared: prints "skipped: ../shared not found" and exits 0.
A head whose detection fails is reported and the run goes on.
Runs with /usr/bin/python3 (numpy); measures come from landmark_eval.py.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import landmark_eval as le  # noqa: E402

REPO = os.path.dirname(HERE)
GROUPS = ('ict', 'ict-face-only', 'lps', 'mediapipe', 'transformed')
SCAN_HEADS = (  # (name, group, path inside shared/data)
    ('lee_perry_smith', 'lps', 'lee_perry_smith/lee_perry_smith.obj'),
    ('canonical_face_model', 'mediapipe', 'mediapipe_canonical/canonical_face_model.obj'))
CONVENTIONS = {'blender': le.AXES_BLENDER, 'xfront': le.AXES_X_FRONT}
MAX_TILT_DEG = 20.0


def parse_args(argv):
    """argv -> argparse namespace, with unset paths resolved against the repo."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--facerig', help='the CLI (default: build/bin/facerig)')
    ap.add_argument('--shared', help='the shared data folder (default: ../shared)')
    ap.add_argument('--out', help='where the set and results go (default: out/bench)')
    ap.add_argument('--ict-count', type=int, default=20)
    ap.add_argument('--seed', type=int, default=1000,
                    help='first ICT seed (>= 1; seed 0 is ict_sample.py\'s default, kept out of the benchmark)')
    ap.add_argument('--names', choices=sorted(le.NAME_SETS), default='geometric',
                    help='landmarks to score (default: the 13 geometric ones)')
    ap.add_argument('--timeout', type=float, default=300, help='seconds per detection')
    ap.add_argument('--build-only', action='store_true', help='build the set, run nothing')
    a = ap.parse_args(argv)
    if a.seed < 1:
        ap.error('--seed must be >= 1')
    a.facerig = a.facerig or os.path.join(REPO, 'build', 'bin', 'facerig')
    a.shared_label = a.shared or '../shared'
    a.shared = a.shared or os.path.join(REPO, '..', 'shared')
    a.out = a.out or os.path.join(REPO, 'out', 'bench')
    return a


# ---------------------------------------------------------------- building the set

def ref_path_of(mesh):
    """MESH.obj -> MESH.landmarks.json (the naming all our data uses)."""
    return os.path.splitext(mesh)[0] + '.landmarks.json'


def make_ict_head(shared, out_dir, seed, face_only):
    """Write one ICT head with ict_sample.py unless it exists.
    Returns the head dict {name, group, mesh, ref}."""
    name = 'ict_%d_0' % seed
    mesh = os.path.join(out_dir, name + '.obj')
    if not (os.path.isfile(mesh) and os.path.isfile(ref_path_of(mesh))):
        cmd = [sys.executable, os.path.join(shared, 'tools', 'ict_sample.py'), out_dir,
               '--seed', str(seed), '--count', '1', '--texture'] + (['--face-only'] if face_only else [])
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return {'name': name, 'group': 'ict-face-only' if face_only else 'ict',
            'mesh': mesh, 'ref': ref_path_of(mesh)}


def base_heads(shared, out_dir, ict_count, seed):
    """The untransformed heads: ICT identities (every fourth face-only) and
    the two scans from shared/data. Returns a list of head dicts."""
    ict_dir = os.path.join(out_dir, 'ict')
    os.makedirs(ict_dir, exist_ok=True)
    heads = [make_ict_head(shared, ict_dir, seed + k, k % 4 == 3) for k in range(ict_count)]
    for name, group, rel in SCAN_HEADS:
        mesh = os.path.join(shared, 'data', rel)
        heads.append({'name': name, 'group': group, 'mesh': mesh, 'ref': ref_path_of(mesh)})
    return heads


def variant_specs(head, index, verts, seed):
    """The transformed variants of one head: list of (suffix, matrix, offset).
    Random values come from (seed, head name), so a head always gets the same
    variants whatever the order of the set. `index` alternates which
    convention goes with which scale."""
    rng = np.random.default_rng([seed, zlib.crc32(head['name'].encode())])
    tilt = le.rotation_about_axis(rng.normal(size=3), math.radians(rng.uniform(0, MAX_TILT_DEG)))
    size = float(np.linalg.norm(verts.max(axis=0) - verts.min(axis=0)))
    # an offset of up to one head diagonal per axis: far enough that the origin
    # says nothing about where the head is
    offset = rng.uniform(-1, 1, 3) * size
    small, large = ('blender', 'xfront') if index % 2 == 0 else ('xfront', 'blender')
    return [('tilt', tilt @ le.AXES_BLENDER, offset),
            ('s0.01_' + small, 0.01 * CONVENTIONS[small], np.zeros(3)),
            ('s100_' + large, 100.0 * CONVENTIONS[large], np.zeros(3))]


def variant_is_cached(mesh, ref, matrix, offset):
    """True when the variant's files exist and were made with this transform."""
    if not (os.path.isfile(mesh) and os.path.isfile(ref)):
        return False
    try:
        t = le.load_landmark_doc(ref).get('transform') or {}
        return (np.allclose(t.get('matrix'), matrix, rtol=1e-9, atol=1e-12)
                and np.allclose(t.get('offset'), offset, rtol=1e-9, atol=1e-12))
    except (ValueError, TypeError):
        return False


def make_variant(head, suffix, matrix, offset, out_dir):
    """Write one transformed copy of `head` (OBJ, MTL, reference landmarks)
    into out_dir unless it is cached. Returns the variant's head dict."""
    name = '%s__%s' % (head['name'], suffix)
    mesh = os.path.join(out_dir, name + '.obj')
    ref = ref_path_of(mesh)
    if not variant_is_cached(mesh, ref, matrix, offset):
        le.transform_obj(head['mesh'], mesh, matrix, offset)
        doc = le.transform_landmarks_doc(le.load_landmark_doc(head['ref']), matrix, offset,
                                         os.path.basename(mesh), source=os.path.abspath(head['ref']))
        with open(ref, 'w') as f:
            json.dump(doc, f, indent=1)
    return {'name': name, 'group': 'transformed', 'base_group': head['group'],
            'source': head['name'], 'variant': suffix, 'mesh': mesh, 'ref': ref}


def build_set(shared, out_dir, ict_count, seed):
    """Build (or reuse) the whole benchmark set. Returns the list of head dicts."""
    heads = base_heads(shared, out_dir, ict_count, seed)
    variants_dir = os.path.join(out_dir, 'variants')
    os.makedirs(variants_dir, exist_ok=True)
    variants = []
    for index, head in enumerate(heads):
        verts = le.read_obj_vertices(head['mesh'])
        for suffix, matrix, offset in variant_specs(head, index, verts, seed):
            variants.append(make_variant(head, suffix, matrix, offset, variants_dir))
    return heads + variants


# ---------------------------------------------------------------- running and scoring

def last_line(text):
    """The last non-empty line of a program's output ('' when none)."""
    lines = [l for l in (text or '').splitlines() if l.strip()]
    return lines[-1].strip() if lines else ''


def run_detector(facerig, mesh, pred, timeout):
    """Run `facerig detect mesh -o pred`. Returns {'ok', 'error', 'wall_ms'};
    a stale pred file is removed first so a failed run cannot be scored."""
    if os.path.exists(pred):
        os.remove(pred)
    start = time.monotonic()
    try:
        proc = subprocess.run([facerig, 'detect', mesh, '-o', pred],
                              capture_output=True, text=True, timeout=timeout)
        error = None if proc.returncode == 0 else 'exit %d: %s' % (proc.returncode, last_line(proc.stderr))
    except subprocess.TimeoutExpired:
        error = 'timed out after %g s' % timeout
    except OSError as e:
        error = 'cannot run: %s' % e
    if error is None and not os.path.isfile(pred):
        error = 'exit 0 but no output file'
    return {'ok': error is None, 'error': error, 'wall_ms': 1000.0 * (time.monotonic() - start)}


def detector_timings(pred):
    """Prediction file -> its "timings_ms" dict ({} when absent)."""
    try:
        timings = le.load_landmark_doc(pred).get('timings_ms')
    except ValueError:
        return {}
    return timings if isinstance(timings, dict) else {}


def run_head(head, facerig, pred_dir, names, timeout):
    """Detect and score one head. Returns the head dict extended with
    'pred', 'ok', 'error', 'wall_ms', 'timings_ms', 'total_ms', 'eval'."""
    pred = os.path.join(pred_dir, head['name'] + '.json')
    result = dict(head, pred=pred, **run_detector(facerig, head['mesh'], pred, timeout))
    result['eval'], result['timings_ms'] = None, {}
    if result['ok']:
        try:
            result['eval'] = le.evaluate_files(pred, head['ref'], head['mesh'], names)
            result['timings_ms'] = detector_timings(pred)
        except ValueError as e:
            result.update(ok=False, error='unreadable output: %s' % e)
    total = result['timings_ms'].get('total')
    result['total_ms'] = float(total) if isinstance(total, (int, float)) else result['wall_ms']
    return result


def per_landmark(results, names):
    """Per-head results -> {name: {'mean', 'max', 'bbox_mean', 'missing',
    'groups': {group: mean}, 'worst': head name}} over the scored heads."""
    table = {}
    for name in names:
        scored = [(r, r['eval']['points'][name]) for r in results if r['eval'] and name in r['eval']['points']]
        nme = [p['nme'] for _, p in scored]
        bbox = [p['bbox'] for _, p in scored if p['bbox'] is not None]
        groups = {g: [p['nme'] for r, p in scored if r['group'] == g] for g in GROUPS}
        worst = max(scored, key=lambda rp: rp[1]['nme'])[0]['name'] if scored else None
        table[name] = {
            'mean': float(np.mean(nme)) if nme else None, 'max': max(nme) if nme else None,
            'bbox_mean': float(np.mean(bbox)) if bbox else None,
            'missing': sum(name in r['eval']['missing'] for r in results if r['eval']),
            'groups': {g: float(np.mean(v)) if v else None for g, v in groups.items()},
            'worst': worst}
    return table


def summary_of(results, table):
    """Per-head results and the per-landmark table -> the summary dict."""
    means = [row['mean'] for row in table.values() if row['mean'] is not None]
    worst_name = max((n for n in table if table[n]['max'] is not None),
                     key=lambda n: table[n]['max'], default=None)
    bbox_over = sum(p['bbox'] is not None and p['bbox'] >= 10.0
                    for r in results if r['eval'] for p in r['eval']['points'].values())
    times = [r['total_ms'] for r in results if r['ok']]
    return {
        'heads': len(results), 'failed': [r['name'] for r in results if not r['ok']],
        'null_where_expected': sum(row['missing'] for row in table.values()),
        'mean_of_means': float(np.mean(means)) if means else None,
        'worst': None if worst_name is None else {
            'landmark': worst_name, 'head': table[worst_name]['worst'], 'nme': table[worst_name]['max']},
        'bbox_at_least_10pct': int(bbox_over),
        'median_total_ms': statistics.median(times) if times else None}


def report_text(table, summary, results):
    """The printed report: one table, then the summary and the failures."""
    header = ['landmark', 'mean NME', 'max NME', 'bbox', 'miss'] + list(GROUPS)
    rows = [[name, le.fmt(row['mean']), le.fmt(row['max']), le.fmt(row['bbox_mean']), str(row['missing'])]
            + [le.fmt(row['groups'][g]) for g in GROUPS] for name, row in table.items()]
    w = summary['worst']
    lines = [
        'NME in % of the inter-ocular distance; bbox = the method\'s measure in %; '
        'group columns: mean NME',
        le.format_table(header, rows), '',
        'heads: %d   mean of means: %s %%   worst: %s' % (
            summary['heads'], le.fmt(summary['mean_of_means']),
            '-' if w is None else '%s on %s (%.2f %%)' % (w['landmark'], w['head'], w['nme'])),
        'failed detections: %d   null where expected: %d   bbox >= 10 %%: %d   median total time: %s ms' % (
            len(summary['failed']), summary['null_where_expected'], summary['bbox_at_least_10pct'],
            le.fmt(summary['median_total_ms'], 1))]
    lines += ['  FAILED %s: %s' % (r['name'], r['error']) for r in results if not r['ok']]
    return '\n'.join(lines)


def main(argv):
    """Build the set, run the benchmark, print and save results. Returns the exit status."""
    args = parse_args(argv)
    if not os.path.isfile(os.path.join(args.shared, 'tools', 'ict_sample.py')):
        print('skipped: %s not found' % args.shared_label)
        return 0
    try:
        heads = build_set(args.shared, args.out, args.ict_count, args.seed)
    except (subprocess.CalledProcessError, OSError, ValueError) as e:
        print('bench_landmarks: cannot build the benchmark set: %s' % e, file=sys.stderr)
        return 2
    print('benchmark set: %d heads in %s' % (len(heads), args.out), file=sys.stderr)
    if args.build_only:
        return 0
    if not os.access(args.facerig, os.X_OK):
        print('bench_landmarks: facerig not found at %s (build it first)' % args.facerig, file=sys.stderr)
        return 2
    pred_dir = os.path.join(args.out, 'pred')
    os.makedirs(pred_dir, exist_ok=True)
    names = le.NAME_SETS[args.names]
    results = []
    for head in heads:
        results.append(run_head(head, args.facerig, pred_dir, names, args.timeout))
        r = results[-1]
        print('%-44s %s' % (r['name'], 'ok %.0f ms' % r['total_ms'] if r['ok'] else 'FAILED: ' + r['error']),
              file=sys.stderr)
    table = per_landmark(results, names)
    summary = summary_of(results, table)
    print(report_text(table, summary, results))
    with open(os.path.join(args.out, 'results.json'), 'w') as f:
        json.dump({'config': {k: v for k, v in vars(args).items()}, 'summary': summary,
                   'landmarks': table, 'heads': results}, f, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
