"""Landmark files, error measures and OBJ helpers shared by the landmark scripts.

Used by eval_landmarks.py (the evaluation CLI), bench_landmarks.py (the
benchmark) and render_landmarks.py (run inside Blender), so every one of them
reads landmarks, measures errors and moves heads around the same way.

Landmark files follow ../shared/data/landmarks.md: a JSON object with
"mesh", "units" and "landmarks" {name: {"xyz": [x, y, z], "vertex": i, ...}
or null}. Files written by `transform_landmarks_doc` add "transform" (how the
head was moved from its source) and "head_axes": three unit vectors, the
head's own x (subject's left), y (up) and z (front) directions expressed in
this file's coordinates. The bounding-box measure uses them so that a tilted
head is still measured along its width, height and depth; without them the
file's x, y, z axes are taken to be the head's.

Needs numpy and the standard library only.
"""
import json
import math
import os

import numpy as np

GEOMETRIC_NAMES = (
    'mouth_corner_L', 'mouth_corner_R', 'eye_outer_L', 'eye_outer_R',
    'eye_inner_L', 'eye_inner_R', 'nose_tip', 'nose_wing_L', 'nose_wing_R',
    'ear_root_L', 'ear_root_R', 'jaw_hinge_L', 'jaw_hinge_R')
TEXTURE_NAMES = (
    'brow_inner_L', 'brow_inner_R', 'brow_outer_L', 'brow_outer_R',
    'lip_upper_center', 'lip_lower_center', 'lip_corner_L', 'lip_corner_R')
ALL_NAMES = GEOMETRIC_NAMES + TEXTURE_NAMES
NAME_SETS = {'geometric': GEOMETRIC_NAMES, 'texture': TEXTURE_NAMES, 'all': ALL_NAMES}

# OBJ (+Y up, face looks +Z) -> Blender (+Z up, face looks -Y): (x, y, z) -> (x, -z, y).
# This is also what Blender's OBJ importer does with axis_forward='-Z', axis_up='Y'.
AXES_BLENDER = np.array([[1.0, 0.0, 0.0],
                         [0.0, 0.0, -1.0],
                         [0.0, 1.0, 0.0]])
# Face looks +X, +Y up, subject's left -Z: (x, y, z) -> (z, y, -x).
AXES_X_FRONT = np.array([[0.0, 0.0, 1.0],
                         [0.0, 1.0, 0.0],
                         [-1.0, 0.0, 0.0]])

# Texture-map statements of an MTL file; their last token is a file name.
_MTL_MAP_KEYS = ('map_ka', 'map_kd', 'map_ks', 'map_ke', 'map_ns', 'map_d', 'map_bump',
                 'bump', 'disp', 'decal', 'refl', 'norm', 'map_pr', 'map_pm')


# ---------------------------------------------------------------- landmark files

def landmark_family(name):
    """Name -> family shared by the L/R pair and related points, e.g.
    'eye_outer_L' -> 'eye_outer', 'lip_upper_center' -> 'lip_center'."""
    if name.endswith(('_L', '_R')):
        return name[:-2]
    if name.startswith('lip_') and name.endswith('_center'):
        return 'lip_center'
    return name


def load_landmark_doc(path):
    """Read a landmark JSON file. Returns the parsed dict.
    Raises ValueError (with the path in the message) when the file is
    unreadable, not JSON, or has no "landmarks" object."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        raise ValueError('%s: cannot read landmark file: %s' % (path, e))
    if not isinstance(doc, dict) or not isinstance(doc.get('landmarks'), dict):
        raise ValueError('%s: no "landmarks" object' % path)
    return doc


def landmark_points(doc):
    """Landmark doc -> {name: np.array(3) or None} for every name it lists.
    Entries without a usable "xyz" count as None (absent)."""
    points = {}
    for name, entry in doc['landmarks'].items():
        xyz = entry.get('xyz') if isinstance(entry, dict) else None
        ok = isinstance(xyz, (list, tuple)) and len(xyz) == 3
        points[name] = np.asarray(xyz, dtype=float) if ok else None
    return points


def head_axes(doc):
    """Landmark doc -> 3x3 array whose rows are the head's x, y, z directions
    in the file's coordinates ("head_axes" field, identity when absent)."""
    axes = doc.get('head_axes')
    return np.eye(3) if axes is None else np.asarray(axes, dtype=float)


def inter_ocular(points):
    """{name: xyz or None} -> |eye_outer_L - eye_outer_R|, or None when either
    eye corner is missing or they coincide."""
    left, right = points.get('eye_outer_L'), points.get('eye_outer_R')
    if left is None or right is None:
        return None
    d = float(np.linalg.norm(left - right))
    return d if d > 0 else None


# ---------------------------------------------------------------- OBJ files

def read_obj_vertices(path):
    """OBJ file -> (N, 3) float array of its `v` positions, in file order.
    Raises ValueError when the file is unreadable or has no vertices."""
    try:
        with open(path) as f:
            rows = [line.split()[1:4] for line in f if line.startswith(('v ', 'v\t'))]
        verts = np.array(rows, dtype=float)
    except (OSError, ValueError) as e:
        raise ValueError('%s: cannot read OBJ vertices: %s' % (path, e))
    if verts.ndim != 2 or verts.shape[0] == 0 or verts.shape[1] != 3:
        raise ValueError('%s: no vertices' % path)
    return verts


def rewrite_mtl(src_mtl, dst_mtl):
    """Write a copy of src_mtl at dst_mtl whose texture paths still resolve
    from dst_mtl's folder. The images are referenced by relative path, not
    copied, so shared data is never duplicated. Paths that do not resolve
    from src_mtl's folder (or are absolute) are kept as they are."""
    src_dir, dst_dir = os.path.dirname(os.path.abspath(src_mtl)), os.path.dirname(os.path.abspath(dst_mtl))
    out = []
    with open(src_mtl) as f:
        for line in f.read().splitlines():
            tokens = line.split()
            if len(tokens) >= 2 and tokens[0].lower() in _MTL_MAP_KEYS and not os.path.isabs(tokens[-1]):
                image = os.path.join(src_dir, tokens[-1])
                if os.path.exists(image):
                    tokens[-1] = os.path.relpath(image, dst_dir)
                    line = ' '.join(tokens)
            out.append(line)
    with open(dst_mtl, 'w') as f:
        f.write('\n'.join(out) + '\n')


def _format_vector(values):
    """Numbers -> OBJ text, space separated."""
    # %.9g keeps ~9 significant digits whatever the scale (x0.01 and x100 heads alike)
    return ' '.join('%.9g' % v for v in values)


def _transform_line(line, matrix, rotation, offset):
    """One OBJ line -> the same line with a `v` position moved (matrix @ p +
    offset) or a `vn` normal rotated; any other line comes back unchanged."""
    if line.startswith(('v ', 'v\t')):
        tokens = line.split()
        p = matrix @ np.array(tokens[1:4], dtype=float) + offset
        # extra tokens (w or vertex colours) ride along untouched
        return ' '.join(['v', _format_vector(p)] + tokens[4:])
    if line.startswith(('vn ', 'vn\t')):
        return 'vn ' + _format_vector(rotation @ np.array(line.split()[1:4], dtype=float))
    return line


def _relink_mtllib(line, src_dir, dst_stem, written):
    """An `mtllib` line of an OBJ in src_dir -> the line for its copy named
    dst_stem.obj: each named MTL is rewritten as dst_stem.mtl (then
    dst_stem_1.mtl, ...) via rewrite_mtl, and its path appended to `written`."""
    names = []
    for name in line.split()[1:]:
        src_mtl = os.path.join(src_dir, name)
        if not os.path.exists(src_mtl):
            names.append(name)   # dangling in the source too; keep it as it was
            continue
        dst_mtl = dst_stem + ('_%d.mtl' % len(written) if written else '.mtl')
        rewrite_mtl(src_mtl, dst_mtl)
        written.append(dst_mtl)
        names.append(os.path.basename(dst_mtl))
    return 'mtllib ' + ' '.join(names)


def transform_obj(src, dst, matrix, offset):
    """Write OBJ `src` as `dst` with every position p replaced by
    matrix @ p + offset (matrix = uniform scale times rotation) and every
    normal rotated alongside; all other lines (vt, f, usemtl, groups...) are
    kept as they are, so vertex order, UVs and materials survive. The MTLs
    are rewritten beside dst (see _relink_mtllib) with texture paths that
    still resolve. Returns the MTL paths written."""
    matrix, offset = np.asarray(matrix, float), np.asarray(offset, float)
    rotation = matrix / np.cbrt(np.linalg.det(matrix))
    src_dir, dst_stem = os.path.dirname(os.path.abspath(src)), os.path.splitext(dst)[0]
    with open(src) as f:
        lines = f.read().splitlines()
    written = []
    out = [_relink_mtllib(line, src_dir, dst_stem, written) if line.startswith('mtllib')
           else _transform_line(line, matrix, rotation, offset) for line in lines]
    with open(dst, 'w') as f:
        f.write('\n'.join(out) + '\n')
    return written


# ---------------------------------------------------------------- rigid / scale transforms

def rotation_about_axis(axis, angle):
    """Unit-free axis (3,) and angle in radians -> 3x3 rotation (Rodrigues)."""
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def transform_landmarks_doc(doc, matrix, offset, mesh_name, source=None):
    """Landmark doc -> new doc for the same head moved by p -> matrix @ p + offset.
    Positions move, vertex indices stay (the OBJ keeps its vertex order),
    other per-landmark fields are kept. "head_axes" is carried through the
    transform and "transform" records it (with `source`, the original file)."""
    matrix, offset = np.asarray(matrix, float), np.asarray(offset, float)
    scale = float(np.cbrt(np.linalg.det(matrix)))
    landmarks = {}
    for name, entry in doc['landmarks'].items():
        if isinstance(entry, dict) and entry.get('xyz') is not None:
            entry = dict(entry, xyz=(matrix @ np.asarray(entry['xyz'], float) + offset).tolist())
        landmarks[name] = entry
    axes = (head_axes(doc) @ (matrix / scale).T).tolist()
    out = {k: v for k, v in doc.items() if k not in ('landmarks', 'head_axes', 'transform')}
    out.update(mesh=mesh_name, landmarks=landmarks, head_axes=axes,
               transform={'matrix': matrix.tolist(), 'offset': offset.tolist(),
                          'scale': scale, 'source': source})
    if scale != 1.0 and 'units' in doc:
        out['units'] = '%s x %g' % (doc['units'], scale)
    return out


# ---------------------------------------------------------------- error measures

def nme_percent(pred, ref, iod):
    """Two points and the reference inter-ocular distance -> NME in %."""
    return 100.0 * float(np.linalg.norm(pred - ref)) / iod


def bbox_extent(verts, axes=None):
    """(N, 3) vertices -> bounding-box width, height, depth along the rows of
    `axes` (the head's x, y, z directions; file axes when None)."""
    axes = np.eye(3) if axes is None else np.asarray(axes, float)
    projected = verts @ axes.T
    return projected.max(axis=0) - projected.min(axis=0)


def bbox_percent(pred, ref, extent, axes=None):
    """The method's measure: the per-axis offsets (along `axes`) divided by
    the bounding-box extent on that axis, combined as the root of the sum of
    squares, in %."""
    axes = np.eye(3) if axes is None else np.asarray(axes, float)
    offsets = axes @ (pred - ref)
    return 100.0 * float(np.sqrt(np.sum((offsets / extent) ** 2)))


def evaluate(pred_points, ref_points, extent=None, axes=None, names=None):
    """Compare predicted with reference landmarks.

    pred_points, ref_points: {name: xyz or None} (see landmark_points);
    extent: bounding-box size along `axes` (bbox_extent), or None to skip the
    method's measure; names: the landmarks to consider (default: every name
    in the reference, in ALL_NAMES order first).
    Returns {'iod', 'points': {name: {'nme', 'bbox', 'dist'}}, 'missing':
    [names null in pred, not in ref], 'skipped': [names null in ref],
    'summary': {'count', 'missing', 'nme_mean', 'nme_max', 'bbox_mean', 'bbox_max'}}.
    Raises ValueError when the reference has no inter-ocular distance."""
    iod = inter_ocular(ref_points)
    if iod is None:
        raise ValueError('reference has no eye_outer_L/eye_outer_R: no inter-ocular distance')
    if names is None:
        names = [n for n in ALL_NAMES if n in ref_points] + sorted(set(ref_points) - set(ALL_NAMES))
    points, missing, skipped = {}, [], []
    for name in names:
        ref, pred = ref_points.get(name), pred_points.get(name)
        if ref is None:
            skipped.append(name)
        elif pred is None:
            missing.append(name)
        else:
            points[name] = {
                'nme': nme_percent(pred, ref, iod),
                'bbox': None if extent is None else bbox_percent(pred, ref, extent, axes),
                'dist': float(np.linalg.norm(pred - ref))}
    return {'iod': iod, 'points': points, 'missing': missing, 'skipped': skipped,
            'summary': summarize(points, missing)}


def summarize(points, missing):
    """Per-point results (see evaluate) -> count, missing count, mean/max of
    NME and of the bbox measure (None when there is nothing to average)."""
    def stats(key):
        values = [p[key] for p in points.values() if p[key] is not None]
        return (float(np.mean(values)), float(np.max(values))) if values else (None, None)
    nme_mean, nme_max = stats('nme')
    bbox_mean, bbox_max = stats('bbox')
    return {'count': len(points), 'missing': len(missing), 'nme_mean': nme_mean,
            'nme_max': nme_max, 'bbox_mean': bbox_mean, 'bbox_max': bbox_max}


def reference_mesh_path(ref_path, ref_doc):
    """The OBJ a reference file names in its "mesh" field, looked up next to
    the reference file; None when the field is absent or the file missing."""
    name = ref_doc.get('mesh')
    if not name:
        return None
    path = os.path.join(os.path.dirname(os.path.abspath(ref_path)), name)
    return path if os.path.isfile(path) else None


def evaluate_files(pred_path, ref_path, mesh_path=None, names=None):
    """Evaluate a prediction file against a reference file.

    mesh_path: the OBJ for the bounding-box measure; None looks up the one
    the reference names (a missing one only skips that measure, with a note).
    Returns evaluate()'s dict plus 'pred', 'ref', 'mesh' (path or None),
    'extent' (list or None), 'notes' (list of strings).
    Raises ValueError on unreadable files or a reference without eye corners."""
    pred_doc, ref_doc = load_landmark_doc(pred_path), load_landmark_doc(ref_path)
    notes = []
    if mesh_path is None:
        mesh_path = reference_mesh_path(ref_path, ref_doc)
        if mesh_path is None:
            notes.append('mesh %r not found next to %s: bbox measure skipped'
                         % (ref_doc.get('mesh'), ref_path))
    axes = head_axes(ref_doc)
    extent = None if mesh_path is None else bbox_extent(read_obj_vertices(mesh_path), axes)
    try:
        result = evaluate(landmark_points(pred_doc), landmark_points(ref_doc), extent, axes, names)
    except ValueError as e:
        raise ValueError('%s: %s' % (ref_path, e))
    result.update(pred=pred_path, ref=ref_path, mesh=mesh_path, notes=notes,
                  extent=None if extent is None else extent.tolist())
    return result


# ---------------------------------------------------------------- text output

def fmt(value, digits=2):
    """Number -> fixed-point text; None -> '-'."""
    return '-' if value is None else '%.*f' % (digits, value)


def format_table(header, rows):
    """Header and rows of strings -> aligned text table (first column left
    aligned, the others right aligned), with a rule under the header."""
    widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]

    def line(cells):
        return '  '.join(str(c).ljust(w) if i == 0 else str(c).rjust(w)
                         for i, (c, w) in enumerate(zip(cells, widths))).rstrip()
    return '\n'.join([line(header), '-' * len(line(header))] + [line(r) for r in rows])

