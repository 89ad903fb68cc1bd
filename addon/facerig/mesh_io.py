"""Blender mesh objects to numpy arrays (and, later, back).

Reads with foreach_get only (no per-vertex Python loops) and never changes the
object or its mesh: the triangulation comes from the mesh's loop triangles
(a runtime cache Blender keeps for drawing), the coordinates are the mesh's
own (modifiers are not applied: the rig is built on the base mesh).
"""
import numpy as np

from .errors import FaceRigError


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
    n = len(mesh.vertices)
    co = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    vertices = co.reshape(n, 3).astype(np.float64)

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
