#!/usr/bin/env python3
"""Landmark detection benchmark: build a set of heads, run facerig, score it.

Usage:
  bench_landmarks.py [--facerig build/bin/facerig] [--shared ../shared]
                     [--out out/bench] [--ict-count 20] [--seed 1000]
                     [--names geometric|texture|all] [--timeout 300]
                     [--no-texture-variants] [--build-only]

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
                And for each textured head above (ICT and Lee Perry-Smith;
                not MediaPipe, whose texture is a UV check pattern):
                <head>__relit (every texture image times a smooth random
                colour light: clearly warm or cold per-channel gains, overall
                brightness 0.6-1.3, a random linear ramp of up to +-25 %
                across the image and a low-frequency ripple) and
                <head>__noisy (a slight blur, a small brightness change and
                Gaussian noise of sigma 8-14 of 255). Geometry and reference
                landmarks are the head's own; the new images are PNGs beside
                the OBJ, its MTL names them, and <head>__<kind>.variant.json
                records the recipe. Decoding needs the built module
                (build/python); without it they are left out with a note, as
                with --no-texture-variants.
Each head is run through `facerig detect MESH -o PRED` (no hints), predictions
go to --out/pred/, and ONE table is printed: per landmark the mean and max
NME over all heads, the mean bounding-box measure, the missing count and the
mean NME per group (ict, ict-face-only, lps, mediapipe, transformed,
texture-variant), then a summary. Full per-head results: --out/results.json.

Defaults are relative to the repository root; paths you give, to the current
folder. No ../shared: prints "skipped: ../shared not found" and exits 0.
A head whose detection fails is reported and the run goes on.
Runs with /usr/bin/python3 (numpy); measures come from landmark_eval.py.
"""
import argparse
import json
import math
import os
import re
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
GROUPS = ('ict', 'ict-face-only', 'lps', 'mediapipe', 'transformed', 'texture-variant')
TEXTURED_GROUPS = ('ict', 'ict-face-only', 'lps')   # MediaPipe's texture is a UV check pattern
TEXTURE_KINDS = ('relit', 'noisy')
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
    ap.add_argument('--no-texture-variants', action='store_true',
                    help='leave out the relit and noisy texture variants')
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


# ---------------------------------------------------------------- texture variants

def texture_tools():
    """(read_obj, write_png) for the texture variants: the built module's
    OBJ + image reader and plot_search.py's PNG writer. Raises RuntimeError
    saying why when the module is missing or cannot decode images."""
    module_dir = os.path.join(REPO, 'build', 'python')
    if module_dir not in sys.path:
        sys.path.insert(0, module_dir)
    try:
        import facerig_native
        from plot_search import write_png
    except ImportError as e:
        raise RuntimeError('the built module cannot be imported (%s)' % e)
    if 'load_images' not in (facerig_native.read_obj.__doc__ or ''):
        raise RuntimeError('facerig_native.read_obj has no load_images')
    return facerig_native.read_obj, write_png


def texture_recipe(head, kind, seed):
    """One texture variant's random values, as a JSON-able dict, and the
    generator its noise is drawn from afterwards. Both come from (seed, head
    name, kind), so a head always gets the same variant whatever the order."""
    rng = np.random.default_rng([seed, zlib.crc32(head['name'].encode()), zlib.crc32(kind.encode())])
    if kind == 'relit':
        tint = float(rng.choice([-1.0, 1.0]) * rng.uniform(0.12, 0.25))   # > 0 warm, < 0 cold
        waves = []
        for _ in range(3):   # the low-frequency part: 0.5-1.5 cycles per image each
            angle, cycles = rng.uniform(0, 2 * math.pi), rng.uniform(0.5, 1.5)
            waves.append([float(cycles * math.cos(angle)), float(cycles * math.sin(angle)),
                          float(rng.uniform(0, 2 * math.pi)), float(rng.uniform(0.02, 0.05))])
        recipe = {'kind': kind, 'gains': [1 + tint, 1 + tint * float(rng.uniform(-0.4, 0.4)), 1 - tint],
                  'brightness': float(rng.uniform(0.6, 1.3)),
                  'ramp_angle': float(rng.uniform(0, 2 * math.pi)),
                  'ramp': float(rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 0.25)), 'waves': waves}
    else:
        recipe = {'kind': kind, 'blur': 'binomial 3x3', 'brightness': float(rng.uniform(0.9, 1.1)),
                  'sigma': float(rng.uniform(8, 14))}
    return recipe, rng


def relight(image, recipe):
    """(H, W, 3) 0-1 image -> the same times the recipe's light: channel gains
    and brightness, a linear ramp across the image (-ramp at one side, +ramp
    at the other) and a few long sine waves."""
    h, w, _ = image.shape
    y, x = np.mgrid[0:h, 0:w]
    x, y = (x + 0.5) / w, (y + 0.5) / h
    d = math.cos(recipe['ramp_angle']) * x + math.sin(recipe['ramp_angle']) * y
    d = 2 * (d - d.min()) / max(float(d.max() - d.min()), 1e-12) - 1
    light = 1 + recipe['ramp'] * d
    for fx, fy, phase, amp in recipe['waves']:
        light += amp * np.sin(2 * math.pi * (fx * x + fy * y) + phase)
    return image * (recipe['brightness'] * np.asarray(recipe['gains']))[None, None, :] * light[..., None]


def add_noise(image, recipe, rng):
    """(H, W, 3) 0-1 image -> blurred (binomial 3x3), brightness changed,
    plus Gaussian noise of the recipe's sigma (in 1/255)."""
    pad = np.pad(image, ((1, 1), (1, 1), (0, 0)), mode='edge')
    blurred = (pad[:-2] + 2 * pad[1:-1] + pad[2:]) / 4
    blurred = (blurred[:, :-2] + 2 * blurred[:, 1:-1] + blurred[:, 2:]) / 4
    return blurred * recipe['brightness'] + rng.normal(0, recipe['sigma'] / 255, image.shape)


def alter_image(image, recipe, rng):
    """Decoded image (0-1 floats) -> the variant's image as uint8."""
    image = np.asarray(image, float)
    out = relight(image, recipe) if recipe['kind'] == 'relit' else add_noise(image, recipe, rng)
    return np.clip(np.rint(out * 255), 0, 255).astype(np.uint8)


def texture_variant_is_cached(mesh, ref, recipe_path, source, recipe):
    """True when the variant's files exist and were made from this head with this recipe."""
    if not all(os.path.isfile(p) for p in (mesh, ref, recipe_path)):
        return False
    try:
        with open(recipe_path) as f:
            done = json.load(f)
    except (OSError, ValueError):
        return False
    folder = os.path.dirname(mesh)
    return (done.get('source') == source and done.get('recipe') == recipe
            and all(os.path.isfile(os.path.join(folder, p)) for p in done.get('images', {})))


def image_file_names(name, head_name, texture_path, image, taken):
    """One source texture of head `head_name` and its decoded image -> (the
    name the variant `name`'s MTL gives it, {file name: image}), e.g.
    ict_4000_0_face.png -> ict_4000_0__relit_face.png; UDIM tiles become
    NAME.<udim>.png. Names in `taken` are avoided."""
    stem = os.path.splitext(os.path.basename(texture_path))[0]
    if isinstance(image, dict):   # drop the tile mark: "<UDIM>" or a tile number
        stem = re.sub(r'[._-]?(<UDIM>|1[0-9]{3})(?=$|[._-])', '', stem) or 'tile'
    if stem.startswith(head_name):
        stem = stem[len(head_name):].lstrip('_.-') or stem
    stem = '%s_%s' % (name, stem)
    while stem in taken:
        stem += '_%d' % len(taken)
    taken.add(stem)
    if isinstance(image, dict):
        return stem + '.<UDIM>.png', {'%s.%d.png' % (stem, udim): tile for udim, tile in image.items()}
    return stem + '.png', {stem + '.png': image}


def relink_textures(mtl, src_dir, renamed):
    """Point the map_Kd lines of `mtl` at the new images: `renamed` maps
    the real path of a source texture to its new name beside the MTL. A
    path is looked up from the MTL's folder and from the source head's."""
    dst_dir = os.path.dirname(os.path.abspath(mtl))
    with open(mtl) as f:
        lines = f.read().splitlines()
    for i, line in enumerate(lines):
        tokens = line.split()
        if len(tokens) >= 2 and tokens[0].lower() == 'map_kd':
            for folder in (dst_dir, src_dir):
                new = renamed.get(os.path.realpath(os.path.join(folder, tokens[-1])))
                if new:
                    lines[i] = ' '.join(tokens[:-1] + [new])
                    break
    with open(mtl, 'w') as f:
        f.write('\n'.join(lines) + '\n')


def make_texture_variant(head, kind, seed, out_dir, tools):
    """Write one texture variant of `head` (same geometry, altered images)
    into out_dir unless it is cached. `tools` is a function returning
    texture_tools() (called only when something must be decoded). Returns
    the variant's head dict, or None (with a printed note) when the head has
    no image to alter."""
    name = '%s__%s' % (head['name'], kind)
    mesh = os.path.join(out_dir, name + '.obj')
    ref, recipe_path = ref_path_of(mesh), os.path.join(out_dir, name + '.variant.json')
    source = os.path.abspath(head['mesh'])
    recipe, rng = texture_recipe(head, kind, seed)
    result = {'name': name, 'group': 'texture-variant', 'base_group': head['group'],
              'source': head['name'], 'variant': kind, 'mesh': mesh, 'ref': ref}
    if texture_variant_is_cached(mesh, ref, recipe_path, source, recipe):
        return result
    read_obj, write_png = tools()
    m = read_obj(head['mesh'], load_images=True)
    renamed, written, taken = {}, {}, set()
    for texture_path, image in zip(m['material_textures'], m['images']):
        key = os.path.realpath(texture_path)
        if image is None or key in renamed:
            continue
        renamed[key], files = image_file_names(name, head['name'], texture_path, image, taken)
        for file_name, pixels in files.items():
            write_png(os.path.join(out_dir, file_name), alter_image(pixels, recipe, rng))
            written[file_name] = os.path.abspath(texture_path)
    for problem in m.get('image_problems', []):
        print('note: %s: %s' % (head['name'], problem), file=sys.stderr)
    if not written:
        print('note: %s has no texture image; no %s variant' % (head['name'], kind), file=sys.stderr)
        return None
    src_dir = os.path.dirname(source)
    for mtl in le.transform_obj(head['mesh'], mesh, np.eye(3), np.zeros(3)):
        relink_textures(mtl, src_dir, renamed)
    doc = dict(le.load_landmark_doc(head['ref']), mesh=os.path.basename(mesh))
    with open(ref, 'w') as f:
        json.dump(doc, f, indent=1)
    with open(recipe_path, 'w') as f:   # last: its presence says the rest is complete
        json.dump({'source': source, 'recipe': recipe, 'images': written}, f, indent=1)
    return result


def texture_variants(heads, seed, out_dir):
    """The relit and noisy variants of every textured head (see the module
    docstring). Without the built module only the cached ones are kept, and
    a note says why the rest are left out."""
    loaded = []

    def tools():
        if not loaded:
            loaded.append(texture_tools())
        return loaded[0]
    variants = []
    for head in heads:
        if head['group'] not in TEXTURED_GROUPS:
            continue
        for kind in TEXTURE_KINDS:
            try:
                variant = make_texture_variant(head, kind, seed, out_dir, tools)
            except RuntimeError as e:
                print('note: texture variants left out: %s' % e, file=sys.stderr)
                return variants
            if variant:
                variants.append(variant)
    return variants


def build_set(shared, out_dir, ict_count, seed, with_textures=True):
    """Build (or reuse) the whole benchmark set: base heads, their
    transformed variants and (with_textures) their texture variants.
    Returns the list of head dicts."""
    heads = base_heads(shared, out_dir, ict_count, seed)
    variants_dir = os.path.join(out_dir, 'variants')
    os.makedirs(variants_dir, exist_ok=True)
    variants = []
    for index, head in enumerate(heads):
        verts = le.read_obj_vertices(head['mesh'])
        for suffix, matrix, offset in variant_specs(head, index, verts, seed):
            variants.append(make_variant(head, suffix, matrix, offset, variants_dir))
    if with_textures:
        variants += texture_variants(heads, seed, variants_dir)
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
        heads = build_set(args.shared, args.out, args.ict_count, args.seed,
                          with_textures=not args.no_texture_variants)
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
