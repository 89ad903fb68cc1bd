"""Render a head with its detected (and optionally reference) landmarks.

Usage (headless):
  blender -b --python scripts/render_landmarks.py -- MESH.obj LANDMARKS.json OUT.png
      [--ref REF.json] [--views front,three_quarter,side]
      [--marker-scale 1.0] [--samples 32] [--size 800]

Imports the OBJ (Blender's OBJ importer: OBJ (x, y, z) -> Blender (x, -z, y);
the landmarks are moved the same way), puts a small emissive sphere at each
detected landmark (one colour per landmark family, radius 1.2 % of the
inter-ocular distance times --marker-scale) and, with --ref, a small white
cube at each reference point, then renders each view with Cycles (soft area
lights, the mesh's own texture when its MTL has one) and pastes the views side
by side into OUT.png.

The camera is framed from the landmarks, so heads in any axis convention and
at any scale come out the same: face centre = mean of the detected points,
front = from the ear/jaw points (the mesh centroid when they are null) toward
the nose tip, up = from the mouth-corner midpoint (the nose when the mouth
is missing) toward the eye-corner midpoint. Marker sizes, camera distance, clipping and light sizes and powers
are all multiples of the inter-ocular distance. A point missing from
LANDMARKS is taken from --ref for framing only.

Exit status: 0 on success, 2 on bad arguments or unreadable input.
"""
import argparse
import math
import os
import shutil
import sys
import tempfile
import time

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import landmark_eval as le  # noqa: E402

VIEWS = {'front': 0.0, 'three_quarter': 45.0, 'side': 90.0}   # yaw toward the subject's left, degrees
FAMILY_COLOURS = {
    'mouth_corner': (1.0, 0.05, 0.05), 'eye_outer': (0.1, 1.0, 0.1), 'eye_inner': (0.0, 0.85, 1.0),
    'nose_tip': (1.0, 1.0, 0.0), 'nose_wing': (1.0, 0.45, 0.0), 'ear_root': (0.15, 0.3, 1.0),
    'jaw_hinge': (1.0, 0.0, 1.0), 'brow_inner': (0.55, 0.25, 1.0), 'brow_outer': (1.0, 0.6, 0.8),
    'lip_center': (1.0, 0.3, 0.5), 'lip_corner': (0.7, 0.0, 0.3)}
OTHER_COLOUR = (0.5, 0.5, 0.5)
MARKER_RADIUS = 0.012      # x inter-ocular distance
VIEW_HALF_HEIGHT = 1.45    # x inter-ocular distance: forehead to chin with a margin
LENS_MM, SENSOR_MM = 85.0, 36.0


# ---------------------------------------------------------------- arguments and input

def parse_args(argv):
    """Arguments after Blender's '--' -> argparse namespace (views as a list)."""
    ap = argparse.ArgumentParser(prog='render_landmarks.py', description=__doc__.split('\n')[0])
    ap.add_argument('mesh')
    ap.add_argument('landmarks')
    ap.add_argument('out')
    ap.add_argument('--ref', help='reference landmarks, drawn as white cubes')
    ap.add_argument('--views', default='front,three_quarter,side',
                    help='comma-separated, from: ' + ', '.join(VIEWS))
    ap.add_argument('--marker-scale', '--scale', type=float, default=1.0,
                    help='marker size factor (sizes are relative to the head anyway)')
    ap.add_argument('--samples', type=int, default=32)
    ap.add_argument('--size', type=int, default=800, help='pixels per view (square)')
    a = ap.parse_args(argv)
    a.views = [v.strip() for v in a.views.split(',') if v.strip()]
    unknown = [v for v in a.views if v not in VIEWS]
    if unknown or not a.views:
        ap.error('--views: unknown %s (choose from %s)' % (', '.join(unknown) or 'none', ', '.join(VIEWS)))
    return a


def script_argv():
    """The arguments Blender passes through after '--'."""
    return sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []


def known_points(doc):
    """Landmark doc (or None) -> {name: xyz} of the non-null points."""
    if doc is None:
        return {}
    return {n: p for n, p in le.landmark_points(doc).items() if p is not None}


# ---------------------------------------------------------------- head frame (OBJ coordinates)

def unit(v):
    """Vector -> unit vector (raises ValueError on a zero vector)."""
    n = float(np.linalg.norm(v))
    if n == 0:
        raise ValueError('degenerate landmark layout')
    return v / n


def mean_of(points, names):
    """Mean of the named points that exist, or None when none does."""
    found = [points[n] for n in names if n in points]
    return np.mean(found, axis=0) if found else None


def head_frame(pred, fallback, verts):
    """Camera frame of the head, in OBJ coordinates.

    pred: {name: xyz} detected points (their mean is the face centre);
    fallback: {name: xyz} used for names pred lacks (e.g. the reference);
    verts: (N, 3) mesh vertices (centroid, and size when there are no eyes).
    Returns {'centre', 'front', 'up', 'left' (unit vectors, right-handed:
    left = up x front), 'size' (inter-ocular distance)}."""
    points = dict(fallback, **pred)
    centre = np.mean(list(pred.values()), axis=0) if pred else verts.mean(axis=0)
    size = le.inter_ocular(points) or 0.25 * float(np.linalg.norm(np.ptp(verts, axis=0)))
    back = mean_of(points, ('ear_root_L', 'ear_root_R', 'jaw_hinge_L', 'jaw_hinge_R'))
    back = verts.mean(axis=0) if back is None else back
    nose = points.get('nose_tip')
    # without a nose tip, assume the OBJ's own convention (face looks +Z, +Y up)
    front = unit(nose - back) if nose is not None else np.array([0.0, 0.0, 1.0])
    eyes = mean_of(points, ('eye_outer_L', 'eye_outer_R', 'eye_inner_L', 'eye_inner_R'))
    # mouth corners first; the nose lies below the eyes too, when they are missing
    below = next((p for p in (mean_of(points, ('mouth_corner_L', 'mouth_corner_R')),
                              mean_of(points, ('nose_wing_L', 'nose_wing_R')), nose) if p is not None), None)
    up = eyes - below if eyes is not None and below is not None else np.array([0.0, 1.0, 0.0])
    up = unit(up - front * float(up @ front))
    return {'centre': centre, 'front': front, 'up': up, 'left': np.cross(up, front), 'size': size}


def frame_to_blender(frame):
    """Head frame in OBJ coordinates -> the same in Blender's (as the importer maps them)."""
    return {k: (le.AXES_BLENDER @ v if isinstance(v, np.ndarray) else v) for k, v in frame.items()}


# ---------------------------------------------------------------- scene

def reset_scene():
    """Start from an empty scene (no default cube, camera or light)."""
    bpy.ops.wm.read_factory_settings(use_empty=True)


def import_obj(path):
    """Import the OBJ as Blender 3.4's importer does: OBJ (x, y, z) -> (x, -z, y).
    Returns the imported objects."""
    before = set(bpy.data.objects)
    bpy.ops.import_scene.obj(filepath=path, axis_forward='-Z', axis_up='Y')
    objects = [o for o in bpy.data.objects if o not in before]
    for o in objects:
        if o.type == 'MESH':
            for poly in o.data.polygons:
                poly.use_smooth = True
    return objects


def emission_material(name, colour, strength=1.0):
    """A flat emissive material: with the Standard view transform the marker
    shows exactly `colour`, whatever the lighting."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.clear()
    emit = nodes.new('ShaderNodeEmission')
    emit.inputs['Color'].default_value = tuple(colour) + (1.0,)
    emit.inputs['Strength'].default_value = strength
    out = nodes.new('ShaderNodeOutputMaterial')
    mat.node_tree.links.new(emit.outputs['Emission'], out.inputs['Surface'])
    return mat


def unit_sphere_mesh():
    """A shared smooth UV sphere of radius 1 (markers are instances of it)."""
    import bmesh
    mesh = bpy.data.meshes.new('marker_sphere')
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=24, v_segments=12, radius=1.0)
    bm.to_mesh(mesh)
    bm.free()
    for poly in mesh.polygons:
        poly.use_smooth = True
    mesh.materials.append(None)   # the slot each marker object fills with its own colour
    return mesh


def unit_cube_mesh():
    """A shared cube with half-edge 1."""
    import bmesh
    mesh = bpy.data.meshes.new('marker_cube')
    bm = bmesh.new()
    bmesh.ops.create_cube(bm, size=2.0)
    bm.to_mesh(mesh)
    bm.free()
    mesh.materials.append(None)
    return mesh


def add_marker(name, mesh, material, location, radius, collection):
    """Place one marker object; markers neither cast shadows nor light the
    face, so they do not change how the surface under them looks."""
    obj = bpy.data.objects.new(name, mesh)
    obj.location = tuple(location)
    obj.scale = (radius, radius, radius)
    obj.material_slots[0].link = 'OBJECT'   # per-object colour on a shared mesh
    obj.material_slots[0].material = material
    obj.visible_shadow = obj.visible_diffuse = obj.visible_glossy = False
    collection.objects.link(obj)
    return obj


def add_landmark_markers(pred, ref, radius):
    """Spheres at the detected points (colour by family) and, for `ref`, white
    cubes. pred/ref: {name: xyz} in OBJ coordinates. Returns the family
    colours used, for the legend."""
    collection = bpy.data.collections.new('landmarks')
    bpy.context.scene.collection.children.link(collection)
    sphere, cube = unit_sphere_mesh(), unit_cube_mesh()
    materials, used = {}, {}
    for name, xyz in pred.items():
        family = le.landmark_family(name)
        colour = FAMILY_COLOURS.get(family, OTHER_COLOUR)
        if family not in materials:
            materials[family] = emission_material('lm_' + family, colour)
        used[family] = colour
        add_marker('pred_' + name, sphere, materials[family], le.AXES_BLENDER @ xyz, radius, collection)
    if ref:
        white = emission_material('lm_reference', (1.0, 1.0, 1.0))
        for name, xyz in ref.items():
            # half-edge 0.75 r: same visual size as the sphere, so neither hides the other
            add_marker('ref_' + name, cube, white, le.AXES_BLENDER @ xyz, 0.75 * radius, collection)
    return used


def look_at_matrix(location, target, up):
    """Camera/light world matrix at `location` looking at `target` with the
    image's up along `up` (Blender cameras look down their local -Z)."""
    from mathutils import Matrix
    z = unit(location - target)
    y = unit(up - z * float(up @ z))
    x = np.cross(y, z)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, location
    return Matrix(m.tolist())


def view_direction(frame, yaw_deg):
    """Unit direction from the face centre to the camera for a view turned
    yaw_deg from the front toward the subject's left."""
    yaw = math.radians(yaw_deg)
    return math.cos(yaw) * frame['front'] + math.sin(yaw) * frame['left']


def camera_distance(frame):
    """Distance at which the view's half height is VIEW_HALF_HEIGHT x size."""
    return VIEW_HALF_HEIGHT * frame['size'] / (0.5 * SENSOR_MM / LENS_MM)


def add_camera(frame):
    """The scene camera, with clipping relative to the head's size."""
    cam = bpy.data.cameras.new('camera')
    cam.lens, cam.sensor_width, cam.sensor_fit = LENS_MM, SENSOR_MM, 'VERTICAL'
    cam.sensor_height = SENSOR_MM
    cam.clip_start, cam.clip_end = 0.01 * frame['size'], 1000.0 * frame['size']
    obj = bpy.data.objects.new('camera', cam)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.scene.camera = obj
    return obj


def add_light(name, power, size):
    """An area light object (power in W, size in scene units)."""
    light = bpy.data.lights.new(name, 'AREA')
    light.energy, light.size = power, size
    obj = bpy.data.objects.new(name, light)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def light_rig(frame):
    """Key, fill and rim area lights, placed per view by place_view. Returns
    [(light object, offset in the view's (right, up, toward camera) basis,
    as multiples of the camera distance)]."""
    s, d = frame['size'], camera_distance(frame)
    # the inverse-square law: power grows with the square of the light's distance
    rig = [('key', (-0.7, 0.6, 0.8), 4.0, 1.8), ('fill', (0.9, -0.1, 0.6), 1.4, 2.5),
           ('rim', (0.3, 0.9, -0.8), 1.5, 1.5)]
    lights = []
    for name, offset, power, size in rig:
        dist = d * float(np.linalg.norm(offset))
        lights.append((add_light(name, power * dist ** 2, size * s), np.array(offset)))
    return lights


def place_view(camera, lights, frame, yaw_deg):
    """Put the camera (and the lights, which follow it) for one view."""
    c, up, d = frame['centre'], frame['up'], camera_distance(frame)
    toward = view_direction(frame, yaw_deg)
    right = np.cross(up, toward)
    camera.matrix_world = look_at_matrix(c + d * toward, c, up)
    for light, (r, u, t) in lights:
        light.matrix_world = look_at_matrix(c + d * (r * right + u * up + t * toward), c, up)


def setup_render(size, samples):
    """Cycles on the CPU, no denoiser (Debian's build has none), plain
    colours (Standard view) so marker colours stay true."""
    scene = bpy.context.scene
    scene.render.engine = 'CYCLES'
    cycles = scene.cycles
    cycles.device = 'CPU'
    cycles.samples = samples
    cycles.use_denoising = False
    # a preview, not a beauty shot: stop converged pixels early and keep
    # bounces few, so three 800 px views of a 30k-vertex head take well under a minute
    cycles.use_adaptive_sampling = True
    cycles.adaptive_threshold, cycles.adaptive_min_samples = 0.03, 8
    cycles.max_bounces, cycles.diffuse_bounces, cycles.glossy_bounces = 3, 1, 1
    cycles.transmission_bounces, cycles.transparent_max_bounces = 2, 4
    cycles.caustics_reflective = cycles.caustics_refractive = False
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.use_persistent_data = True   # keep the BVH between views
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_mode = 'RGB'
    scene.view_settings.view_transform = 'Standard'
    world = bpy.data.worlds.new('world')
    world.color = (0.05, 0.05, 0.06)   # no nodes: a plain, scale-free ambient
    world.use_nodes = False
    scene.world = world


# ---------------------------------------------------------------- rendering and composing

def render_views(camera, lights, frame, views, tmp_dir):
    """Render each view to tmp_dir. Returns the PNG paths in view order."""
    paths = []
    for view in views:
        place_view(camera, lights, frame, VIEWS[view])
        path = os.path.join(tmp_dir, view + '.png')
        bpy.context.scene.render.filepath = path
        bpy.ops.render.render(write_still=True)
        paths.append(path)
    return paths


def image_pixels(path):
    """PNG -> (H, W, 4) float array (rows bottom to top, as Blender stores them)."""
    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return px.reshape(h, w, 4)


def compose(paths, out, gap=4):
    """Paste the images side by side (gap pixels of dark grey between) into out (PNG)."""
    tiles = [image_pixels(p) for p in paths]
    h = tiles[0].shape[0]
    spacer = np.full((h, gap, 4), (0.2, 0.2, 0.2, 1.0), dtype=np.float32)
    parts = [tiles[0]]
    for t in tiles[1:]:
        parts += [spacer, t]
    sheet = np.concatenate(parts, axis=1)
    img = bpy.data.images.new('sheet', sheet.shape[1], h, alpha=False)
    img.pixels.foreach_set(sheet.ravel())
    img.filepath_raw = os.path.abspath(out)
    img.file_format = 'PNG'
    img.save()


def print_legend(used, with_ref):
    """The colour key on stdout (the image itself carries no text)."""
    for family, colour in used.items():
        print('  %-13s rgb(%d, %d, %d)' % ((family,) + tuple(int(255 * c) for c in colour)))
    if with_ref:
        print('  %-13s white cube' % 'reference')


def main(argv):
    """Render the landmark sheet. Returns the exit status."""
    start = time.monotonic()
    args = parse_args(argv)
    try:
        pred_doc = le.load_landmark_doc(args.landmarks)
        ref_doc = le.load_landmark_doc(args.ref) if args.ref else None
        verts = le.read_obj_vertices(args.mesh)
    except ValueError as e:
        print('render_landmarks: %s' % e, file=sys.stderr)
        return 2
    pred, ref = known_points(pred_doc), known_points(ref_doc)
    try:
        frame = head_frame(pred, ref, verts)
    except ValueError as e:
        print('render_landmarks: %s' % e, file=sys.stderr)
        return 2
    reset_scene()
    import_obj(os.path.abspath(args.mesh))
    setup_render(args.size, args.samples)
    used = add_landmark_markers(pred, ref, MARKER_RADIUS * args.marker_scale * frame['size'])
    bl_frame = frame_to_blender(frame)
    camera, lights = add_camera(bl_frame), light_rig(bl_frame)
    tmp_dir = tempfile.mkdtemp(prefix='render_landmarks_')
    try:
        compose(render_views(camera, lights, bl_frame, args.views, tmp_dir), args.out)
    finally:
        shutil.rmtree(tmp_dir, ignore_errors=True)
    print('wrote %s (%s) in %.1f s' % (args.out, ', '.join(args.views), time.monotonic() - start))
    print_legend(used, bool(ref))
    return 0


if __name__ == '__main__':
    sys.exit(main(script_argv()))
