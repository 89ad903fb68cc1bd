#!/usr/bin/env python3
"""Compare the muscle rig's ARKit expressions with ICT FaceKit's artist-made ones.

Usage:
  /usr/bin/python3 scripts/compare_ict_expressions.py --seeds 7000-7004
        [--neutral] [--work /tmp/facerig_ict_compare] [--no-texture]
        [--json OUT.json] [--shared ../shared] [--repo .]

For each ICT head (random identities written by shared/tools/ict_sample.py,
cached in --work; --neutral adds ICT's generic neutral head) the landmarks
are detected and the rig is built as the add-on would. Then, for every
ARKit shape of native/data/arkit.json that ICT also has, our displacement
(the rig posed with that shape's controls minus the rest head) is compared
with the artist's (ICT's expression offsets at weight 1), over ICT's face
region only (vertices 0-9408: no scalp, teeth, eyeballs or lashes):

  cosine   cosine similarity of the two flattened displacement fields:
           1 = same pattern of motion, 0 = unrelated, < 0 = opposite.
           It ignores overall amplitude (the 20 degrees of jawOpen or a
           contraction of 1 do not matter to it).
  scale    the best factor s for ours (least squares, <ours, artist> /
           <ours, ours>): > 1 means our shape is too weak. For jawOpen,
           s * (arkit.json's angle) is the jaw angle that would match best.
  error    mean per-vertex distance |s * ours - artist| after that scale,
           in % of the inter-ocular distance (reference outer eye corners).
  artist   mean per-vertex artist displacement, % IOD, for scale: an error
           close to it means we explain little of the motion.

ARKit names map to ICT's as xxxLeft/xxxRight -> xxx_L/xxx_R; a name without
side (browInnerUp) is ICT's own, or the sum of ICT's _L and _R halves.
Shapes empty in arkit.json or absent from ICT are listed as "no control".

The issue's four checks (cosine >= 0.7) follow the table: jaw open (jawOpen),
blink (eyeBlinkLeft), smile (mouthSmileLeft), brow raise (browInnerUp);
a check passes when every head reaches 0.7 (mean and min are shown).

It is a measurement, not a test: exit status 0 once any head was measured,
1 when none could be, 2 when the shared data folder is missing.
Runs with /usr/bin/python3 (numpy) and the built module build/python.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import landmark_eval as le  # noqa: E402

FACE_VERTS = 9409          # ICT region "face": vertices [0, 9409)
ICT_VERTS = 26719          # every ICT head, the generic neutral included
ISSUE_TARGET = 0.7
ISSUE_CHECKS = (           # (check, ARKit shape)
    ('jaw open', 'jawOpen'),
    ('blink', 'eyeBlinkLeft'),
    ('smile', 'mouthSmileLeft'),
    ('brow raise', 'browInnerUp'))
IMPORT_RETRIES = 5         # the module may be mid-rebuild by someone else
IMPORT_WAIT_S = 30


def parse_seeds(text):
    """'7000-7004' or '7000,7003,7010-7012' -> sorted list of ints."""
    seeds = set()
    for part in filter(None, (p.strip() for p in text.split(','))):
        lo, _, hi = part.partition('-')
        seeds.update(range(int(lo), int(hi or lo) + 1))
    return sorted(seeds)


def parse_args(argv):
    """argv -> argparse namespace with the default paths resolved."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', default='7000-7004', type=parse_seeds,
                    help='ICT identity seeds, e.g. 7000-7004 or 7000,7010 (default 7000-7004)')
    ap.add_argument('--neutral', action='store_true', help="also ICT's generic neutral head")
    ap.add_argument('--work', default='/tmp/facerig_ict_compare',
                    help='where sampled heads are written and cached')
    ap.add_argument('--texture', dest='texture', action='store_true', default=True,
                    help='paint a texture so the colour landmarks are found (default)')
    ap.add_argument('--no-texture', dest='texture', action='store_false')
    ap.add_argument('--json', help='also write the per-head results here')
    ap.add_argument('--repo', default=os.path.dirname(HERE), help='the repository root')
    ap.add_argument('--shared', help='the shared data folder (default: REPO/../shared)')
    a = ap.parse_args(argv)
    a.shared = a.shared or os.path.join(a.repo, '..', 'shared')
    return a


def import_native(repo):
    """The built module, retried for a while since another engineer may be
    rewriting the .so while we start."""
    sys.path.insert(0, os.path.join(repo, 'build', 'python'))
    for attempt in range(IMPORT_RETRIES):
        try:
            import facerig_native
            return facerig_native
        except ImportError as e:
            if attempt == IMPORT_RETRIES - 1:
                raise
            print('facerig_native not importable (%s); retrying in %d s' % (e, IMPORT_WAIT_S),
                  file=sys.stderr)
            time.sleep(IMPORT_WAIT_S)


# ---------------------------------------------------------------- heads

def sampled_head(shared, work, seed, texture):
    """Write ICT head `seed` with ict_sample.py unless cached.
    Returns {name, mesh, ref}."""
    # textured and plain heads share file names, so they get their own folders
    out_dir = os.path.join(work, 'texture' if texture else 'plain')
    name = 'ict_%d_0' % seed
    mesh = os.path.join(out_dir, name + '.obj')
    ref = os.path.join(out_dir, name + '.landmarks.json')
    if not (os.path.isfile(mesh) and os.path.isfile(ref)):
        os.makedirs(out_dir, exist_ok=True)
        cmd = [sys.executable, os.path.join(shared, 'tools', 'ict_sample.py'), out_dir,
               '--seed', str(seed), '--count', '1'] + (['--texture'] if texture else [])
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return {'name': name, 'mesh': mesh, 'ref': ref}


def neutral_head(shared):
    """ICT's generic neutral head (untextured: no colour landmarks)."""
    folder = os.path.join(shared, 'data', 'ict_facekit')
    return {'name': 'ict_neutral', 'mesh': os.path.join(folder, 'neutral.obj'),
            'ref': os.path.join(folder, 'neutral.landmarks.json')}


def check_ict_order(mesh, ict_triangles, path):
    """The artist offsets are indexed in ICT's vertex order, so the mesh as
    read must keep it: same vertex count and the very same triangles as
    ICT's neutral.obj (any reordering would renumber them)."""
    if len(mesh['vertices']) != ICT_VERTS:
        raise ValueError('%s: %d vertices, ICT has %d' % (path, len(mesh['vertices']), ICT_VERTS))
    if not np.array_equal(mesh['triangles'], ict_triangles):
        raise ValueError('%s: triangles differ from ICT neutral.obj (vertex order changed?)' % path)


def rig_head(native, head, ict_triangles, presets_text):
    """Read, detect, build (made to pose the presets without folds, as the
    add-on builds it). Returns (rest vertices, rig, inter-ocular distance,
    note on where the IOD came from)."""
    mesh = native.read_obj(head['mesh'], load_images=True)
    check_ict_order(mesh, ict_triangles, head['mesh'])
    verts = np.asarray(mesh['vertices'], dtype=np.float64)
    ref_doc = le.load_landmark_doc(head['ref'])
    det = native.detect_landmarks(verts, mesh['triangles'], uvs=mesh.get('corner_uvs'),
                                  triangle_materials=mesh.get('triangle_material'),
                                  images=mesh.get('images'))
    rig = native.build_rig(verts, mesh['triangles'], det, presets=presets_text)
    iod, source = le.inter_ocular(le.landmark_points(ref_doc)), 'reference'
    if iod is None:
        iod, source = le.inter_ocular(le.landmark_points(det)), 'detected'
    if iod is None:
        raise ValueError('%s: no outer eye corners' % head['mesh'])
    return verts, rig, iod, source


# ---------------------------------------------------------------- shapes

def load_artist_shapes(shared):
    """ICT's expression offsets: {ICT name: (N, 3) float64}."""
    modes = np.load(os.path.join(shared, 'data', 'ict_facekit', 'modes.npz'))
    return {str(n): modes['expression'][i].astype(np.float64)
            for i, n in enumerate(modes['expression_names'])}


def ict_names_for(arkit_name, ict_names):
    """ARKit shape name -> the ICT expressions whose sum is its counterpart
    ([] when ICT has none). ICT's own spelling wins (mouthLeft is a whole
    shape there, not the left half of 'mouth')."""
    if arkit_name in ict_names:
        return [arkit_name]
    for suffix, side in (('Left', '_L'), ('Right', '_R')):
        if arkit_name.endswith(suffix):
            name = arkit_name[:-len(suffix)] + side
            return [name] if name in ict_names else []
    halves = [arkit_name + '_L', arkit_name + '_R']
    return halves if all(h in ict_names for h in halves) else []


def pair_shapes(arkit_presets, artist):
    """arkit.json presets + ICT shapes -> (compared, uncontrolled):
    compared is a list of {arkit, ict, controls, artist (N, 3)};
    uncontrolled lists the ARKit names we cannot compare, with why."""
    compared, uncontrolled = [], []
    for preset in arkit_presets:
        name, controls = preset['name'], preset['controls']
        ict = ict_names_for(name, artist)
        if not controls:
            uncontrolled.append((name, 'empty in arkit.json'))
        elif not ict:
            uncontrolled.append((name, 'not in ICT'))
        else:
            compared.append({'arkit': name, 'ict': ict, 'controls': controls,
                             'artist': sum(artist[n] for n in ict)})
    return compared, uncontrolled


# ---------------------------------------------------------------- measures

def compare_fields(ours, theirs, iod):
    """Two (F, 3) displacement fields -> cosine, best scale of ours, mean
    error after that scale and mean artist magnitude (both % IOD). Cosine
    and scale are None when we do not move the face at all."""
    a, b = ours.ravel(), theirs.ravel()
    aa, ab, bb = float(a @ a), float(a @ b), float(b @ b)
    artist_pct = 100.0 * float(np.linalg.norm(theirs, axis=1).mean()) / iod
    if aa == 0.0 or bb == 0.0:
        return {'cosine': None, 'scale': None, 'error_pct': artist_pct, 'artist_pct': artist_pct}
    scale = ab / aa
    error = float(np.linalg.norm(scale * ours - theirs, axis=1).mean())
    return {'cosine': ab / math.sqrt(aa * bb), 'scale': scale,
            'error_pct': 100.0 * error / iod, 'artist_pct': artist_pct}


def measure_head(rig, rest, iod, shapes):
    """{ARKit name: compare_fields result} for one rigged head."""
    face = slice(0, FACE_VERTS)
    results = {}
    for shape in shapes:
        ours = rig.evaluate(rest, controls=shape['controls']) - rest
        results[shape['arkit']] = compare_fields(ours[face], shape['artist'][face], iod)
    return results


def blink_closure(rig, rest, iod, artist):
    """How closed the left eye ends: the largest gap between its rims (% IOD)
    as modelled, after the artist's eyeBlink_L and after ours. ICT's
    expressions are offsets made on its mean face, so on a wide-eyed
    identity the artist's blink leaves the eye open, and a low cosine there
    says as much about the offset as about our blink."""
    gap = lambda x: 100.0 * rig.eyelid_gap(x, 'L') / iod
    return {'open': gap(rest), 'artist': gap(rest + artist['eyeBlink_L']),
            'ours': gap(rig.evaluate(rest, blink_L=1.0))}


def stats(values):
    """Numbers (None = not measurable) -> (mean, min) of the others, or (None, None)."""
    values = [v for v in values if v is not None]
    return (sum(values) / len(values), min(values)) if values else (None, None)


def summarize(shapes, per_head):
    """Per-head results -> {ARKit name: mean/min cosine, mean error, artist
    magnitude and scale over the heads}."""
    table = {}
    for shape in shapes:
        name = shape['arkit']
        rows = [head[name] for head in per_head.values()]
        cos_mean, cos_min = stats([r['cosine'] for r in rows])
        table[name] = {'ict': shape['ict'], 'cosine_mean': cos_mean, 'cosine_min': cos_min,
                       'error_pct_mean': stats([r['error_pct'] for r in rows])[0],
                       'artist_pct_mean': stats([r['artist_pct'] for r in rows])[0],
                       'scale_mean': stats([r['scale'] for r in rows])[0]}
    return table


def issue_checks(table, per_head):
    """The four checks of the issue: list of {check, shape, mean, min,
    passing heads, heads, pass}."""
    checks = []
    for check, shape in ISSUE_CHECKS:
        row = table.get(shape)
        cosines = [h[shape]['cosine'] for h in per_head.values() if shape in h]
        passing = sum(1 for c in cosines if c is not None and c >= ISSUE_TARGET)
        checks.append({'check': check, 'shape': shape,
                       'mean': row and row['cosine_mean'], 'min': row and row['cosine_min'],
                       'passing': passing, 'heads': len(cosines),
                       'pass': bool(cosines) and passing == len(cosines)})
    return checks


# ---------------------------------------------------------------- report

def jaw_angle_note(table, compared):
    """'best jaw angle' line: the arkit.json angle times jawOpen's best scale."""
    row = table.get('jawOpen')
    shape = next((s for s in compared if s['arkit'] == 'jawOpen'), None)
    if not row or row['scale_mean'] is None or 'jaw' not in shape['controls']:
        return None
    angle = shape['controls']['jaw']
    return ('best jaw angle for jawOpen: %.1f degrees (arkit.json has %g, best scale %.2f)'
            % (row['scale_mean'] * angle, angle, row['scale_mean']))


def report_text(table, checks, compared, uncontrolled, heads, closure):
    """Everything measured -> the printed report."""
    rows = [[name, ' + '.join(r['ict']), le.fmt(r['cosine_mean'], 3), le.fmt(r['cosine_min'], 3),
             le.fmt(r['error_pct_mean']), le.fmt(r['artist_pct_mean']), le.fmt(r['scale_mean'])]
            for name, r in table.items()]
    header = ['ARKit shape', 'ICT', 'cos mean', 'cos min', 'err % IOD', 'artist % IOD', 'scale']
    lines = ['%d heads: %s' % (len(heads), ', '.join(heads)),
             'over ICT face vertices 0-%d; err = mean |scale*ours - artist| after the best scale'
             % (FACE_VERTS - 1), '',
             le.format_table(header, rows)]
    for reason in sorted({why for _, why in uncontrolled}):
        names = [name for name, why in uncontrolled if why == reason]
        lines += ['', 'no control (%s): %s' % (reason, ', '.join(names))]
    note = jaw_angle_note(table, compared)
    if note:
        lines += ['', note]
    check_rows = [[c['check'], c['shape'], le.fmt(c['mean'], 3), le.fmt(c['min'], 3),
                   '%d/%d' % (c['passing'], c['heads']), 'PASS' if c['pass'] else 'FAIL']
                  for c in checks]
    lines += ['', 'issue checks (cosine >= %.1f on every head):' % ISSUE_TARGET,
              le.format_table(['check', 'shape', 'cos mean', 'cos min', 'heads ok', ''], check_rows)]
    if closure:
        rows = [[name, le.fmt(c['open']), le.fmt(c['artist']), le.fmt(c['ours'])] for name, c in closure.items()]
        lines += ['', "left eye's largest gap between the rims, % IOD (closed: <= 1):",
                  le.format_table(['head', 'open', 'artist eyeBlink_L', 'our blink_L'], rows)]
    return '\n'.join(lines)


# ---------------------------------------------------------------- main

def heads_to_measure(args):
    """The head dicts the options ask for; sampling failures are reported and skipped."""
    heads = [neutral_head(args.shared)] if args.neutral else []
    for seed in args.seeds:
        try:
            heads.append(sampled_head(args.shared, args.work, seed, args.texture))
        except (OSError, subprocess.CalledProcessError) as e:
            print('seed %d: cannot sample the head: %s' % (seed, e), file=sys.stderr)
    return heads


def main(argv):
    """Run the comparison; returns the exit status."""
    args = parse_args(argv)
    if not os.path.isfile(os.path.join(args.shared, 'data', 'ict_facekit', 'modes.npz')):
        print('compare_ict_expressions: shared data not found at %s (ICT FaceKit modes.npz '
              'is needed); give --shared' % os.path.abspath(args.shared), file=sys.stderr)
        return 2
    native = import_native(args.repo)
    with open(os.path.join(args.repo, 'native', 'data', 'arkit.json')) as f:
        arkit = native.parse_presets(f.read())
    with open(os.path.join(args.repo, 'native', 'data', 'presets.json')) as f:
        presets_text = f.read()
    compared, uncontrolled = pair_shapes(arkit, load_artist_shapes(args.shared))

    ict_triangles = native.read_obj(neutral_head(args.shared)['mesh'], load_images=False)['triangles']
    artist = load_artist_shapes(args.shared)
    per_head, iods, closure = {}, {}, {}
    for head in heads_to_measure(args):
        try:
            rest, rig, iod, source = rig_head(native, head, ict_triangles, presets_text)
        except (ValueError, RuntimeError, native.InputError) as e:
            print('%s: skipped: %s' % (head['name'], e), file=sys.stderr)
            continue
        per_head[head['name']] = measure_head(rig, rest, iod, compared)
        if 'eyeBlink_L' in artist:
            closure[head['name']] = blink_closure(rig, rest, iod, artist)
        iods[head['name']] = {'iod': iod, 'source': source}
    if not per_head:
        print('compare_ict_expressions: no head could be measured', file=sys.stderr)
        return 1

    table = summarize(compared, per_head)
    checks = issue_checks(table, per_head)
    print(report_text(table, checks, compared, uncontrolled, list(per_head), closure))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'face_vertices': FACE_VERTS, 'target_cosine': ISSUE_TARGET,
                       'heads': iods, 'per_head': per_head, 'blink_closure': closure, 'table': table, 'checks': checks,
                       'no_control': dict(uncontrolled),
                       'controls': {s['arkit']: s['controls'] for s in compared}}, f, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
