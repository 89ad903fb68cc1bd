"""Render a head posed in its expression presets, as a labelled grid.

Usage (headless):
  blender -b --factory-startup --python scripts/render_expressions.py -- MESH.obj OUT.png
      [--rig RIG.json] [--presets native/data/presets.json]
      [--expressions LIST] [--columns 4] [--size 400] [--samples 16]
      [--view front|three_quarter|side] [--hide-materials PATTERNS]
      [--facerig build/bin/facerig] [--work-dir DIR]

The posing is done by the facerig CLI: without --rig, `facerig rig MESH.obj`
builds the rig first (into a temporary directory); then, per expression,
`facerig pose MESH.obj --rig RIG.json --presets P.json --expression NAME`
writes the posed head as an OBJ, which is imported into Blender (its own
texture from its MTL, as render_landmarks.py does), rendered with Cycles and
pasted into OUT.png with the preset's name and its "about" text above it.

--expressions: comma-separated preset names from the presets table, each
optionally NAME=WEIGHT (passed on to `facerig pose`) or a shell-style pattern
('viseme_*'); 'all' means every preset in the table's order. The default is
the expression set: neutral, the seven emotions (smile, surprise, anger, fear,
sadness, disgust, confusion), blink, blink_L, blink_R and mouth_open (12
cells, 3 rows of 4), restricted to the names the table has.

The camera is the same for every cell: it is framed once, from the rest
head's landmarks in RIG.json ("landmarks" and "frame", OBJ coordinates, moved
into Blender's the way the OBJ importer moves the mesh: (x, y, z) -> (x, -z, y)).
The view spans from above the brows down to below the chin, with room for
the widest jaw opening among the chosen expressions; the chin is found on the
mesh's midline below the mouth. Lights, clipping and camera distance come
from render_landmarks.py and scale with the face.

--hide-materials (default '*occlusion*,*lacrimal*,*eyeblend*,*lash*'; 'none'
for everything): faces whose material name matches are not drawn. These are
the overlay shells some heads carry (ICT FaceKit's eye occlusion, tear line,
eye blend and lash cards) that need alpha textures and would otherwise cover
the eyes with opaque blobs.

Each posed OBJ's mtllib is pointed at copies of the source MTLs written into
the work directory with image paths relative to it: `facerig pose` keeps the
source MTL, whose relative image paths Blender's importer would look up from
the posed OBJ's folder and miss (the head would render untextured magenta).

--work-dir keeps the rig, the posed OBJs and the cell renders there (default:
a temporary directory, removed afterwards).

Exit status: 0 on success, 1 when facerig fails, 2 on bad arguments or
unreadable input.
"""
import argparse
import errno
import fnmatch
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import bpy
import numpy as np

SCRIPTS = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(SCRIPTS)
sys.path.insert(0, SCRIPTS)
import render_landmarks as rl  # noqa: E402  (its main only runs as a script)

DEFAULT_FACERIG = os.path.join(os.environ.get('FACERIG_BUILD_DIR', os.path.join(REPO, 'build')), 'bin', 'facerig')
DEFAULT_PRESETS = os.path.join(REPO, 'native', 'data', 'presets.json')
DEFAULT_EXPRESSIONS = ('neutral', 'smile', 'surprise', 'anger', 'fear', 'sadness', 'disgust',
                       'confusion', 'blink', 'blink_L', 'blink_R', 'mouth_open')
EYE_NAMES = ('eye_outer_L', 'eye_outer_R', 'eye_inner_L', 'eye_inner_R')
MOUTH_NAMES = (('mouth_corner_L', 'mouth_corner_R'), ('lip_corner_L', 'lip_corner_R'),
               ('lip_upper_center', 'lip_lower_center'))
BROW_NAMES = ('brow_inner_L', 'brow_inner_R', 'brow_outer_L', 'brow_outer_R')
# framing, as multiples of the eye-to-mouth height (eye-corner midpoint to mouth-corner midpoint)
ABOVE_BROWS = 0.25          # forehead shown above the highest brow point
BELOW_CHIN = 0.08           # margin under the chin, on top of the jaw opening
CHIN_RANGE = (0.55, 1.4)    # where the chin may lie below the mouth
# overlay shells drawn with alpha textures in their own apps (ICT FaceKit's eye
# occlusion, tear line, eye blend, lash cards): opaque here, they hide the eyes
DEFAULT_HIDE = '*occlusion*,*lacrimal*,*eyeblend*,*lash*'
RETRIES, RETRY_WAIT_S = 4, 30.0   # facerig being rebuilt ("text file busy")

# grid colours (display values) and spacing
BACKGROUND = (0.12, 0.12, 0.13)
GAP_COLOUR = (0.25, 0.25, 0.27)
NAME_COLOUR = (1.0, 1.0, 1.0)
ABOUT_COLOUR = (0.72, 0.72, 0.75)
GAP = 4

# ---------------------------------------------------------------- a 5x7 bitmap font

# rows top to bottom, '#' on; 7 rows stand on the baseline, 2 more hang below it
_FONT = {
    'A': '.###. #...# #...# ##### #...# #...# #...#', 'B': '####. #...# #...# ####. #...# #...# ####.',
    'C': '.###. #...# #.... #.... #.... #...# .###.', 'D': '####. #...# #...# #...# #...# #...# ####.',
    'E': '##### #.... #.... ####. #.... #.... #####', 'F': '##### #.... #.... ####. #.... #.... #....',
    'G': '.###. #...# #.... #.### #...# #...# .####', 'H': '#...# #...# #...# ##### #...# #...# #...#',
    'I': '.###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.', 'J': '..### ...#. ...#. ...#. ...#. #..#. .##..',
    'K': '#...# #..#. #.#.. ##... #.#.. #..#. #...#', 'L': '#.... #.... #.... #.... #.... #.... #####',
    'M': '#...# ##.## #.#.# #.#.# #...# #...# #...#', 'N': '#...# #...# ##..# #.#.# #..## #...# #...#',
    'O': '.###. #...# #...# #...# #...# #...# .###.', 'P': '####. #...# #...# ####. #.... #.... #....',
    'Q': '.###. #...# #...# #...# #.#.# #..#. .##.#', 'R': '####. #...# #...# ####. #.#.. #..#. #...#',
    'S': '.#### #.... #.... .###. ....# ....# ####.', 'T': '##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..',
    'U': '#...# #...# #...# #...# #...# #...# .###.', 'V': '#...# #...# #...# #...# #...# .#.#. ..#..',
    'W': '#...# #...# #...# #.#.# #.#.# #.#.# .#.#.', 'X': '#...# #...# .#.#. ..#.. .#.#. #...# #...#',
    'Y': '#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..', 'Z': '##### ....# ...#. ..#.. .#... #.... #####',
    'a': '..... ..... .###. ....# .#### #...# .####', 'b': '#.... #.... #.##. ##..# #...# #...# ####.',
    'c': '..... ..... .###. #.... #.... #...# .###.', 'd': '....# ....# .##.# #..## #...# #...# .####',
    'e': '..... ..... .###. #...# ##### #.... .###.', 'f': '..##. .#..# .#... ###.. .#... .#... .#...',
    'g': '..... ..... .#### #...# #...# #...# .#### ....# .###.',
    'h': '#.... #.... #.##. ##..# #...# #...# #...#', 'i': '..#.. ..... .##.. ..#.. ..#.. ..#.. .###.',
    'j': '...#. ..... ..##. ...#. ...#. ...#. ...#. #..#. .##..',
    'k': '#.... #.... #..#. #.#.. ##... #.#.. #..#.', 'l': '.##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###.',
    'm': '..... ..... ##.#. #.#.# #.#.# #.#.# #.#.#', 'n': '..... ..... #.##. ##..# #...# #...# #...#',
    'o': '..... ..... .###. #...# #...# #...# .###.',
    'p': '..... ..... ####. #...# #...# #...# ####. #.... #....',
    'q': '..... ..... .#### #...# #...# #...# .#### ....# ....#',
    'r': '..... ..... #.##. ##..# #.... #.... #....', 's': '..... ..... .###. #.... .###. ....# ####.',
    't': '.#... .#... ###.. .#... .#... .#..# ..##.', 'u': '..... ..... #...# #...# #...# #..## .##.#',
    'v': '..... ..... #...# #...# #...# .#.#. ..#..', 'w': '..... ..... #...# #...# #.#.# #.#.# .#.#.',
    'x': '..... ..... #...# .#.#. ..#.. .#.#. #...#',
    'y': '..... ..... #...# #...# #...# #...# .#### ....# .###.',
    'z': '..... ..... ##### ...#. ..#.. .#... #####',
    '0': '.###. #...# #..## #.#.# ##..# #...# .###.', '1': '..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.',
    '2': '.###. #...# ....# ...#. ..#.. .#... #####', '3': '##### ...#. ..#.. ...#. ....# #...# .###.',
    '4': '...#. ..##. .#.#. #..#. ##### ...#. ...#.', '5': '##### #.... ####. ....# ....# #...# .###.',
    '6': '..##. .#... #.... ####. #...# #...# .###.', '7': '##### ....# ...#. ..#.. .#... .#... .#...',
    '8': '.###. #...# #...# .###. #...# #...# .###.', '9': '.###. #...# #...# .#### ....# ...#. .##..',
    ' ': '..... ..... ..... ..... ..... ..... .....',
    '_': '..... ..... ..... ..... ..... ..... ..... #####',
    '-': '..... ..... ..... .###. ..... ..... .....', '.': '..... ..... ..... ..... ..... .##.. .##..',
    ',': '..... ..... ..... ..... ..... .##.. .##.. ..#.. .#...',
    ':': '..... .##.. .##.. ..... .##.. .##.. .....', '=': '..... ..... ##### ..... ##### ..... .....',
    '+': '..... ..#.. ..#.. ##### ..#.. ..#.. .....', '/': '....# ....# ...#. ..#.. .#... #.... #....',
    '(': '...#. ..#.. .#... .#... .#... ..#.. ...#.', ')': '.#... ..#.. ...#. ...#. ...#. ..#.. .#...',
    "'": '..#.. ..#.. ..... ..... ..... ..... .....', '"': '.#.#. .#.#. ..... ..... ..... ..... .....',
    '!': '..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..', '?': '.###. #...# ....# ...#. ..#.. ..... ..#..',
    '*': '..... ..#.. #.#.# .###. #.#.# ..#.. .....', '%': '##..# ##..# ...#. ..#.. .#... #..## #..##',
}
GLYPH_W, GLYPH_H, LINE_H = 5, 7, 9   # LINE_H: with the descender rows
GLYPHS = {}
for _ch, _rows in _FONT.items():
    _g = np.zeros((LINE_H, GLYPH_W), dtype=bool)
    for _r, _row in enumerate(_rows.split()):
        _g[_r] = [c == '#' for c in _row]
    GLYPHS[_ch] = _g


def text_mask(text, scale):
    """Text -> (9 scale, 6 scale len(text)) bool mask, top row first (characters
    the font lacks are drawn as '?')."""
    if not text:
        return np.zeros((LINE_H * scale, 0), dtype=bool)
    cells = [np.pad(GLYPHS.get(ch, GLYPHS['?']), ((0, 0), (0, 1))) for ch in text]
    mask = np.concatenate(cells, axis=1)[:, :-1]
    return np.kron(mask, np.ones((scale, scale), dtype=bool))


def text_width(n_chars, scale):
    """Pixel width of n_chars characters at scale."""
    return max(0, (GLYPH_W + 1) * n_chars - 1) * scale


def wrap(text, max_chars, max_lines):
    """Word-wrap text into at most max_lines lines of max_chars; cut with '..'."""
    lines, words = [], text.split()
    while words and len(lines) < max_lines:
        line = words.pop(0)[:max_chars]
        while words and len(line) + 1 + len(words[0]) <= max_chars:
            line += ' ' + words.pop(0)
        lines.append(line)
    if words and lines:
        lines[-1] = lines[-1][:max_chars - 2].rstrip() + '..'
    return lines


def draw_text(image, text, x, y, scale, colour):
    """Draw text into image (H, W, 3, top row first) with its top-left at (x, y),
    clipped to the image."""
    mask = text_mask(text, scale)
    h = min(mask.shape[0], image.shape[0] - y)
    w = min(mask.shape[1], image.shape[1] - x)
    if h > 0 and w > 0:
        image[y:y + h, x:x + w][mask[:h, :w]] = colour


# ---------------------------------------------------------------- arguments, presets, facerig

def parse_args(argv):
    """Arguments after Blender's '--' -> argparse namespace."""
    ap = argparse.ArgumentParser(prog='render_expressions.py', description=__doc__.split('\n')[0])
    ap.add_argument('mesh')
    ap.add_argument('out')
    ap.add_argument('--rig', help='rig JSON from `facerig rig` (default: built here)')
    ap.add_argument('--presets', default=DEFAULT_PRESETS, help='presets table (default: %(default)s)')
    ap.add_argument('--expressions', default='',
                    help="comma-separated NAME[=WEIGHT] or patterns, or 'all' (default: %s)"
                    % ','.join(DEFAULT_EXPRESSIONS))
    ap.add_argument('--columns', type=int, default=4)
    ap.add_argument('--size', type=int, default=400, help='pixels per cell render (square)')
    ap.add_argument('--samples', type=int, default=16)
    ap.add_argument('--view', default='front', choices=sorted(rl.VIEWS))
    ap.add_argument('--hide-materials', default=DEFAULT_HIDE,
                    help="faces whose material name matches one of these patterns are not drawn "
                    "(case-insensitive; 'none' draws everything; default: %(default)s)")
    ap.add_argument('--facerig', default=DEFAULT_FACERIG, help='the CLI (default: %(default)s)')
    ap.add_argument('--work-dir', help='keep the rig, posed OBJs and cell renders here')
    a = ap.parse_args(argv)
    hide = a.hide_materials.strip()
    a.hide_materials = [] if hide.lower() in ('', 'none') else [h.strip().lower() for h in hide.split(',') if h.strip()]
    if a.columns < 1 or a.size < 16 or a.samples < 1:
        ap.error('--columns, --size and --samples must be positive (size at least 16)')
    return a


def load_presets(path):
    """Presets table -> {name: entry} in file order. Raises ValueError."""
    try:
        with open(path) as f:
            presets = json.load(f)['presets']
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ValueError('%s: cannot read the presets table: %s' % (path, e))
    if not isinstance(presets, dict) or not presets:
        raise ValueError('%s: no presets' % path)
    return presets


def select_expressions(spec, presets):
    """--expressions value -> [(name, weight or None)]. Raises ValueError on
    names the table lacks and on bad weights."""
    spec = spec.strip()
    if not spec:
        chosen = [n for n in DEFAULT_EXPRESSIONS if n in presets] or list(presets)
        return [(n, None) for n in chosen]
    if spec == 'all':
        return [(n, None) for n in presets]
    out = []
    for item in (s.strip() for s in spec.split(',')):
        if not item:
            continue
        name, _, weight = item.partition('=')
        name = name.strip()
        if weight:
            try:
                weight = float(weight)
            except ValueError:
                raise ValueError('--expressions: bad weight in %r' % item)
        else:
            weight = None
        if name in presets:
            out.append((name, weight))
            continue
        matches = fnmatch.filter(presets, name)
        if not matches:
            raise ValueError('--expressions: no preset %r (the table has: %s)' % (name, ', '.join(presets)))
        out += [(n, weight) for n in matches]
    if not out:
        raise ValueError('--expressions: nothing chosen')
    return out


def expression_label(name, weight):
    """(name, weight) -> the cell's title and the --expression argument."""
    return name if weight is None else '%s=%g' % (name, weight)


def run_facerig(facerig, args):
    """Run the CLI; retry while it is being rebuilt. Raises RuntimeError on failure."""
    cmd = [facerig] + list(args)
    for attempt in range(RETRIES + 1):
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            transient = e.errno in (errno.ETXTBSY, errno.EACCES, errno.ENOENT)
            message = str(e)
        else:
            if proc.returncode == 0:
                return proc
            message = (proc.stderr or proc.stdout).strip()
            transient = any(s in message.lower() for s in ('text file busy', 'permission denied'))
        if not transient or attempt == RETRIES:
            raise RuntimeError('%s: %s' % (' '.join(cmd), message))
        print('render_expressions: facerig unavailable (%s), retrying in %.0f s' % (message, RETRY_WAIT_S),
              file=sys.stderr)
        time.sleep(RETRY_WAIT_S)


def pose_all(facerig, mesh, rig, presets_path, expressions, work_dir):
    """Pose the head once per expression. Returns the posed OBJ paths."""
    paths, mtl_copies = [], {}
    for i, (name, weight) in enumerate(expressions):
        out = os.path.join(work_dir, 'pose_%02d_%s.obj' % (i, name))
        run_facerig(facerig, ['pose', mesh, '--rig', rig, '--presets', presets_path,
                              '--expression', expression_label(name, weight), '-o', out])
        relink_mtl(out, work_dir, mtl_copies)
        paths.append(out)
    return paths


def relink_mtl(obj_path, work_dir, copies):
    """Point the posed OBJ's mtllib at copies of its MTLs in work_dir whose
    texture paths are relative to work_dir. `facerig pose` points mtllib at
    the source MTL, whose image paths are relative to the source's folder,
    but Blender's importer looks images up from the OBJ's folder, so without
    this the texture would not load. copies: {source MTL: copy}, shared
    between the poses."""
    obj_dir = os.path.dirname(os.path.abspath(obj_path))
    with open(obj_path) as f:
        lines = f.read().split('\n')
    changed = False
    for i, line in enumerate(lines):
        if not line.startswith('mtllib'):
            continue
        names = []
        for name in line.split()[1:]:
            src = os.path.normpath(os.path.join(obj_dir, name))
            if src not in copies and os.path.exists(src):
                copies[src] = os.path.join(work_dir, 'mtl_%d_%s' % (len(copies), os.path.basename(src)))
                rl.le.rewrite_mtl(src, copies[src])
            names.append(os.path.relpath(copies[src], obj_dir) if src in copies else name)
        lines[i], changed = 'mtllib ' + ' '.join(names), True
    if changed:
        with open(obj_path, 'w') as f:
            f.write('\n'.join(lines))


# ---------------------------------------------------------------- framing (OBJ coordinates)

def max_jaw_degrees(expressions, presets):
    """Widest jaw opening (degrees) among the chosen expressions."""
    jaw = [float(presets[n].get('jaw', 0.0)) * (1.0 if w is None else w) for n, w in expressions]
    return max([0.0] + jaw)


def find_chin(verts, mid, em, left, up, front):
    """Up-coordinate of the chin's lowest point: the lowest vertex on the
    midline below the mouth that is still about as far forward as the mouth
    corners (below it the surface turns back to the neck). mid: eye-and-mouth
    midpoint; em: eye-to-mouth height. None when no vertex qualifies."""
    rel = verts - mid
    x, y, z = rel @ left, rel @ up, rel @ front
    mouth_y = -0.5 * em   # mid lies halfway between the eye line and the mouth
    near = ((np.abs(x) < 0.08 * em) & (y < mouth_y - CHIN_RANGE[0] * em)
            & (y > mouth_y - CHIN_RANGE[1] * em) & (z > -0.35 * em))
    if not near.any():
        return None
    return float(y[near].min() + mid @ up)


def face_frame(rig, verts, jaw_degrees):
    """Camera frame for every cell, in OBJ coordinates, as render_landmarks
    wants it ({'centre', 'front', 'up', 'left', 'size'}). Its 'size' is the
    unit render_landmarks scales the view by (half height = VIEW_HALF_HEIGHT
    x size); here it is set so the view spans brows to chin. Falls back to
    render_landmarks' own framing when eyes or mouth are missing."""
    pts = {n: np.asarray(p, dtype=float) for n, p in (rig.get('landmarks') or {}).items() if p is not None}
    fallback = rl.head_frame(pts, {}, verts)
    frame = rig.get('frame') or {}
    try:
        up = rl.unit(np.asarray(frame['up'], dtype=float))
        front = np.asarray(frame['front'], dtype=float)
        front = rl.unit(front - up * float(front @ up))
    except (KeyError, TypeError, ValueError):
        up, front = fallback['up'], fallback['front']
    left = np.cross(up, front)
    eyes = rl.mean_of(pts, EYE_NAMES)
    mouth = next((m for m in (rl.mean_of(pts, names) for names in MOUTH_NAMES) if m is not None), None)
    em = float((eyes - mouth) @ up) if eyes is not None and mouth is not None else 0.0
    if em <= 0:
        return fallback
    mid = 0.5 * (eyes + mouth)
    brows = [float(pts[n] @ up) for n in BROW_NAMES if n in pts]
    top = max(brows + [float(eyes @ up) + 0.4 * em]) + ABOVE_BROWS * em
    chin = find_chin(verts, mid, em, left, up, front)
    mouth_y = float(mouth @ up)
    if chin is None:
        chin = mouth_y - 0.8 * em
    # the jaw turns about its hinges: turn the chin (at the face's depth) about them
    theta = math.radians(min(jaw_degrees, 60.0))
    hinge = rl.mean_of(pts, ('jaw_hinge_L', 'jaw_hinge_R'))
    if hinge is not None:
        vy, vz = chin - float(hinge @ up), float((mid - hinge) @ front)
        drop = vy - (vy * math.cos(theta) - vz * math.sin(theta))
    else:
        drop = 1.4 * em * math.sin(theta)
    bottom = chin - drop - BELOW_CHIN * em
    half = 0.5 * (top - bottom)
    centre = mid + up * (0.5 * (top + bottom) - float(mid @ up))
    return {'centre': centre, 'front': front, 'up': up, 'left': left, 'size': half / rl.VIEW_HALF_HEIGHT}


# ---------------------------------------------------------------- rendering

def hide_faces(objects, patterns):
    """Delete the faces whose material name matches one of the patterns.
    Returns the names of the materials hidden."""
    import bmesh
    hidden = set()
    for o in objects:
        if o.type != 'MESH' or not patterns:
            continue
        slots = {i for i, slot in enumerate(o.material_slots) if slot.material is not None
                 and any(fnmatch.fnmatch(slot.material.name.lower(), p) for p in patterns)}
        if not slots:
            continue
        hidden.update(o.material_slots[i].material.name.split('.')[0] for i in slots)
        bm = bmesh.new()
        bm.from_mesh(o.data)
        bmesh.ops.delete(bm, geom=[f for f in bm.faces if f.material_index in slots], context='FACES')
        bm.to_mesh(o.data)
        bm.free()
    return hidden


def remove_objects(objects):
    """Delete the objects and the data nothing uses any more."""
    meshes = [o.data for o in objects if o.type == 'MESH']
    for o in objects:
        bpy.data.objects.remove(o, do_unlink=True)
    for m in meshes:
        if m.users == 0:
            bpy.data.meshes.remove(m)
    bpy.data.orphans_purge(do_recursive=True)


def render_cells(posed, frame, view, size, samples, work_dir, hide=()):
    """Render each posed OBJ with one fixed camera. Returns (H, W, 3) arrays, top row first."""
    rl.reset_scene()
    rl.setup_render(size, samples)
    bl_frame = rl.frame_to_blender(frame)
    camera, lights = rl.add_camera(bl_frame), rl.light_rig(bl_frame)
    rl.place_view(camera, lights, bl_frame, rl.VIEWS[view])
    tiles = []
    for i, path in enumerate(posed):
        t0 = time.monotonic()
        objects = rl.import_obj(os.path.abspath(path))
        hidden = hide_faces(objects, hide)
        if hidden and i == 0:
            print('render_expressions: not drawn: %s' % ', '.join(sorted(hidden)))
        png = os.path.join(work_dir, 'cell_%02d.png' % i)
        bpy.context.scene.render.filepath = png
        bpy.ops.render.render(write_still=True)
        remove_objects(objects)
        tiles.append(rl.image_pixels(png)[::-1, :, :3])
        print('render_expressions: %s rendered in %.1f s' % (os.path.basename(path), time.monotonic() - t0))
    return tiles


# ---------------------------------------------------------------- the grid

def label_layout(size):
    """Cell width -> (name scale, about scale, label strip height)."""
    name_scale = max(1, min(4, size // 130))
    about_scale = max(1, name_scale - 1)
    pad = 2 * name_scale
    height = pad + LINE_H * name_scale + pad + 2 * LINE_H * about_scale + pad
    return name_scale, about_scale, height


def draw_label(strip, title, about, size):
    """Fill one cell's label strip: the title, then up to two lines of about."""
    name_scale, about_scale, _ = label_layout(size)
    pad = 2 * name_scale
    while name_scale > 1 and text_width(len(title), name_scale) > size - 2 * pad:
        name_scale -= 1
    max_chars = max(1, (size - 2 * pad + 1) // ((GLYPH_W + 1) * name_scale))
    if len(title) > max_chars:
        title = title[:max_chars - 2] + '..'
    draw_text(strip, title, (size - text_width(len(title), name_scale)) // 2, pad, name_scale, NAME_COLOUR)
    lines = wrap(about, max(1, (size - 2 * pad + about_scale) // ((GLYPH_W + 1) * about_scale)), 2)
    y = pad + LINE_H * label_layout(size)[0] + pad
    for line in lines:
        x = (size - text_width(len(line), about_scale)) // 2
        draw_text(strip, line, x, y, about_scale, ABOUT_COLOUR)
        y += LINE_H * about_scale


def compose_grid(tiles, titles, abouts, columns, heading):
    """Cells (render under its label strip) in rows of `columns`, a heading
    line on top. Returns the sheet (H, W, 3), top row first. Cells may be
    taller or wider than square; the labels fit the cell's width."""
    tile_h, size = tiles[0].shape[:2]
    _, _, strip_h = label_layout(size)
    cell_h = strip_h + tile_h
    columns = min(columns, len(tiles))
    rows = -(-len(tiles) // columns)
    width = columns * size + (columns + 1) * GAP
    head_scale = label_layout(size)[0]
    head_h = LINE_H * head_scale + 4 * head_scale
    while head_scale > 1 and text_width(len(heading), head_scale) > width - 4 * head_scale:
        head_scale -= 1   # a smaller font in the same bar before cutting the text
    height = head_h + rows * cell_h + (rows + 1) * GAP
    sheet = np.empty((height, width, 3), dtype=np.float32)
    sheet[:] = GAP_COLOUR
    sheet[:head_h] = BACKGROUND
    max_chars = (width - 4 * head_scale) // ((GLYPH_W + 1) * head_scale)
    draw_text(sheet, heading[:max_chars], 2 * head_scale, 2 * head_scale, head_scale, NAME_COLOUR)
    for i, tile in enumerate(tiles):
        r, c = divmod(i, columns)
        x = GAP + c * (size + GAP)
        y = head_h + GAP + r * (cell_h + GAP)
        strip = np.empty((strip_h, size, 3), dtype=np.float32)
        strip[:] = BACKGROUND
        draw_label(strip, titles[i], abouts[i], size)
        sheet[y:y + strip_h, x:x + size] = strip
        sheet[y + strip_h:y + cell_h, x:x + size] = tile
    return sheet   # the unused cells of the last row keep the gap colour


def save_png(sheet, out):
    """(H, W, 3) display values, top row first -> PNG at out."""
    h, w, _ = sheet.shape
    rgba = np.concatenate([sheet[::-1], np.ones((h, w, 1), dtype=np.float32)], axis=2)
    img = bpy.data.images.new('sheet', w, h, alpha=False)
    img.pixels.foreach_set(np.clip(rgba, 0.0, 1.0).ravel())
    img.filepath_raw = os.path.abspath(out)
    img.file_format = 'PNG'
    img.save()
    bpy.data.images.remove(img)


# ---------------------------------------------------------------- main

def main(argv):
    """Render the expression grid. Returns the exit status."""
    start = time.monotonic()
    args = parse_args(argv)
    mesh = os.path.abspath(args.mesh)
    if not os.path.isfile(args.facerig):
        print('render_expressions: no facerig CLI at %s (see --facerig)' % args.facerig, file=sys.stderr)
        return 2
    try:
        presets = load_presets(args.presets)
        expressions = select_expressions(args.expressions, presets)
        verts = rl.le.read_obj_vertices(mesh)
    except ValueError as e:
        print('render_expressions: %s' % e, file=sys.stderr)
        return 2
    work_dir = os.path.abspath(args.work_dir) if args.work_dir else tempfile.mkdtemp(prefix='render_expr_')
    os.makedirs(work_dir, exist_ok=True)
    try:
        rig_path = os.path.abspath(args.rig) if args.rig else os.path.join(work_dir, 'rig.json')
        try:
            if not args.rig:
                run_facerig(args.facerig, ['rig', mesh, '-o', rig_path])
            with open(rig_path) as f:
                rig = json.load(f)
        except (OSError, ValueError) as e:
            print('render_expressions: %s: %s' % (rig_path, e), file=sys.stderr)
            return 2
        t_pose = time.monotonic()
        posed = pose_all(args.facerig, mesh, rig_path, os.path.abspath(args.presets), expressions, work_dir)
        t_pose = time.monotonic() - t_pose
        frame = face_frame(rig, verts, max_jaw_degrees(expressions, presets))
        t_render = time.monotonic()
        tiles = render_cells(posed, frame, args.view, args.size, args.samples, work_dir,
                             args.hide_materials)
        t_render = time.monotonic() - t_render
        titles = [expression_label(n, w) for n, w in expressions]
        abouts = [str(presets[n].get('about', '')) for n, _ in expressions]
        heading = '%s  %s view  %d samples' % (os.path.basename(mesh), args.view, args.samples)
        save_png(compose_grid(tiles, titles, abouts, args.columns, heading), args.out)
    except RuntimeError as e:
        print('render_expressions: %s' % e, file=sys.stderr)
        return 1
    finally:
        if not args.work_dir:
            shutil.rmtree(work_dir, ignore_errors=True)
    print('wrote %s: %d expressions (%s) in %.1f s (posing %.1f s, rendering %.1f s)'
          % (args.out, len(expressions), ', '.join(titles), time.monotonic() - start, t_pose, t_render))
    return 0


if __name__ == '__main__':
    sys.exit(main(rl.script_argv()))
