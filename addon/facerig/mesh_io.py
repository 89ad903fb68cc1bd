"""Blender mesh objects to numpy arrays (and, later, back): geometry, UVs,
and the colour the materials' images or colour attributes give the mesh.

Reads with foreach_get only (no per-vertex Python loops) and never changes the
object or its mesh: the triangulation comes from the mesh's loop triangles
(a runtime cache Blender keeps for drawing), the coordinates are the mesh's
own (its Basis shape key when it has one; modifiers are not applied: the rig
is built on the base mesh).
"""
import os
import re

import numpy as np

from .errors import FaceRigError

OWN_PREFIX = "FaceRig_"


def _check(obj):
    if obj is None:
        raise FaceRigError("No object given: select the head mesh")
    if obj.type != 'MESH':
        raise FaceRigError("'%s' is not a mesh (it is a %s object)" % (obj.name, obj.type.lower()))
    if obj.mode == 'EDIT':
        raise FaceRigError("'%s' is in Edit Mode: switch to Object Mode first" % obj.name)
    mesh = obj.data
    if len(mesh.vertices) == 0:
        raise FaceRigError("'%s' has an empty mesh (no vertices)" % obj.name)
    if len(mesh.polygons) == 0:
        raise FaceRigError("'%s' has no faces (only %d loose vertices/edges)" % (obj.name, len(mesh.vertices)))
    return mesh


def world_matrix(obj):
    """The object's world matrix as a (4, 4) float64 array."""
    return np.array(obj.matrix_world, dtype=np.float64).reshape(4, 4)


def transform_points(matrix, points):
    """(4, 4) matrix applied to (N, 3) points."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def rest_positions(obj):
    """(N, 3) float64: the mesh's reference shape key (Basis) when it has
    shape keys, else its vertices. The rig is built on, and its keys are
    relative to, these positions."""
    mesh = obj.data
    n = len(mesh.vertices)
    co = np.empty(n * 3, dtype=np.float32)
    key = mesh.shape_keys
    (key.reference_key.data if key is not None else mesh.vertices).foreach_get("co", co)
    return co.reshape(n, 3).astype(np.float64)


def mesh_arrays(obj, use_world_space=False, with_uvs=True):
    """A mesh object as arrays for the native core.

    Returns (vertices (N, 3) float64, triangles (T, 3) int32, uvs (3T, 2)
    float64 per triangle corner from the active UV layer, or None when the
    mesh has none or with_uvs is False). Vertex i is the mesh's vertex i.
    With use_world_space the object's world matrix is applied to the
    vertices (and, for a mirroring matrix, the triangle corners are swapped
    so that the surface keeps facing outwards).
    Raises FaceRigError for a non-mesh object, an empty mesh or Edit Mode.
    """
    mesh = _check(obj)
    vertices = rest_positions(obj)

    mesh.calc_loop_triangles()
    tris = mesh.loop_triangles
    t = len(tris)
    if t == 0:
        raise FaceRigError("'%s' has no faces that can be triangulated" % obj.name)
    triangles = np.empty(t * 3, dtype=np.int32)
    tris.foreach_get("vertices", triangles)
    triangles = triangles.reshape(t, 3)

    uvs = None
    layer = mesh.uv_layers.active if with_uvs else None
    if layer is not None and len(layer.data) == len(mesh.loops):
        loops = np.empty(t * 3, dtype=np.int32)
        tris.foreach_get("loops", loops)
        uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
        layer.data.foreach_get("uv", uv)
        uvs = uv.reshape(-1, 2)[loops].astype(np.float64).reshape(t, 3, 2)

    if use_world_space:
        m = world_matrix(obj)
        vertices = transform_points(m, vertices)
        if np.linalg.det(m[:3, :3]) < 0.0:
            triangles = triangles[:, [0, 2, 1]]
            if uvs is not None:
                uvs = uvs[:, [0, 2, 1]]
    if uvs is not None:
        uvs = np.ascontiguousarray(uvs.reshape(t * 3, 2))
    return np.ascontiguousarray(vertices), np.ascontiguousarray(triangles), uvs


def _base_color_image(material):
    """The image that paints a material: the Image Texture node feeding the
    Principled BSDF's Base Color (followed back through other nodes, e.g. a
    Hue/Saturation or Mix in between), else the node tree's active image
    node, else None."""
    if material is None or not material.use_nodes or material.node_tree is None:
        return None
    nodes = material.node_tree.nodes
    for bsdf in (n for n in nodes if n.type == 'BSDF_PRINCIPLED'):
        todo = [bsdf.inputs["Base Color"]]
        seen = set()
        while todo:
            socket = todo.pop()
            for link in socket.links:
                node = link.from_node
                if node.name in seen:
                    continue
                seen.add(node.name)
                if node.type == 'TEX_IMAGE' and node.image is not None:
                    return node.image
                todo.extend(node.inputs)
    active = nodes.active
    if active is not None and active.type == 'TEX_IMAGE' and active.image is not None:
        return active.image
    return next((n.image for n in nodes if n.type == 'TEX_IMAGE' and n.image is not None), None)


# Images with more texels than this are read by the core from their file
# when Blender holds them as that file says: Blender's float pixels of a 16k
# image take 4 GB, and a copy as many again, where the core keeps 768 MB.
FROM_FILE_TEXELS = 4096 * 4096
# What the core's decoder (stb_image) reads as Blender does: 8-bit sRGB
# values (not HDR, EXR or TIFF).
_CORE_READS = {".png", ".jpg", ".jpeg", ".tga", ".bmp", ".psd", ".gif", ".ppm", ".pgm", ".pnm"}


def _image_pixels(image):
    """An image as the core takes it: an (H, W, 4) float32 array with rows
    from the top (Blender stores the bottom row first), or the file path for
    UDIM tiles (the core reads every tile) and for large unedited images on
    disk, or None when it has no pixels."""
    if image.source == 'TILED':
        return _udim_path(image.filepath_from_user())
    w, h = image.size
    path = _unchanged_file(image)
    if path is not None and w * h > FROM_FILE_TEXELS:
        return path
    channels = image.channels
    if w == 0 or h == 0 or len(image.pixels) != w * h * channels:
        return None
    px = np.empty(w * h * channels, dtype=np.float32)
    image.pixels.foreach_get(px)
    px = px.reshape(h, w, channels)[::-1]
    if channels == 1:
        px = np.repeat(px, 3, axis=2)
    return np.ascontiguousarray(px[..., :4] if channels >= 3 else px[..., :3])


def _unchanged_file(image):
    """The file an image shows, when Blender holds it just as the file says
    (not packed, painted, generated or scaled) and the core can decode it."""
    if image.source != 'FILE' or image.packed_file is not None or image.is_dirty:
        return None
    path = image.filepath_from_user()
    if os.path.splitext(path)[1].lower() not in _CORE_READS or not os.path.isfile(path):
        return None
    return path


def _udim_path(path):
    """A tiled image's path with the "<UDIM>" token the core expands (Blender
    may store one tile's name, face.1001.png, instead)."""
    return path if "<UDIM>" in path else re.sub(r"\.1\d{3}\.", ".<UDIM>.", path)


def _vertex_colours(mesh):
    """The active colour attribute averaged per vertex as (N, 3) sRGB 0-1,
    or None when the mesh has none."""
    attrs = getattr(mesh, "color_attributes", None)
    attr = attrs.active_color if attrs is not None else None
    if attr is None or attr.name.startswith(OWN_PREFIX):   # our own pictures are not the skin's colour
        return None
    n = len(attr.data)
    rgba = np.empty(n * 4, dtype=np.float32)
    try:
        attr.data.foreach_get("color_srgb", rgba)
    except (AttributeError, TypeError, RuntimeError):
        attr.data.foreach_get("color", rgba)
    rgba = rgba.reshape(n, 4)
    if attr.domain == 'POINT':
        return rgba[:, :3].astype(np.float64)
    corner_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner_vertex)
    sums = np.zeros((len(mesh.vertices), 3))
    counts = np.zeros(len(mesh.vertices))
    np.add.at(sums, corner_vertex, rgba[:, :3])
    np.add.at(counts, corner_vertex, 1.0)
    return sums / np.maximum(counts, 1.0)[:, None]


def surface_colour(obj):
    """What colours the mesh, for the texture landmarks.

    Returns (triangle_materials (T,) int32 material slot of each loop
    triangle, images [one per material slot: pixel array, UDIM path or
    None], vertex_colours (N, 3) or None, notes [why a slot gave no
    colour]). Reads only; nothing is changed.
    """
    mesh = _check(obj)
    mesh.calc_loop_triangles()
    t = len(mesh.loop_triangles)
    materials = np.empty(t, dtype=np.int32)
    mesh.loop_triangles.foreach_get("material_index", materials)
    images, notes = [], []
    for slot in obj.material_slots:
        image = _base_color_image(slot.material)
        pixels = None if image is None else _image_pixels(image)
        if image is not None and pixels is None:
            notes.append("image '%s' of material '%s' has no pixels (file missing?)" % (image.name, slot.name))
        images.append(pixels)
    return materials, images, _vertex_colours(mesh), notes
