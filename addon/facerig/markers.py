"""Landmark markers: one empty per landmark in the "FaceRig Landmarks" collection.

Markers are empties named FaceRig_<landmark> at world positions, tagged with
the custom property "facerig_landmark" (the landmark name) and "facerig_head"
(the head object they mark, an ID pointer that survives renaming). Only
tagged empties are ever removed, and only the given head's, so the user's own
objects and other heads' markers stay untouched. An artist drags a wrong
marker and "Rebuild rig" reads them back (`read_markers`).
"""
import bpy
import numpy as np
from mathutils import Vector

COLLECTION_NAME = "FaceRig Landmarks"
PREFIX = "FaceRig_"
TAG = "facerig_landmark"
SOURCE = "facerig_source"
HEAD = "facerig_head"


def marker_name(landmark):
    return PREFIX + landmark


def is_marker(obj):
    return obj.type == 'EMPTY' and TAG in obj.keys()


def find_collection():
    return bpy.data.collections.get(COLLECTION_NAME)


def _marks(obj, head):
    return head is None or obj.get(HEAD) == head


def markers(collection=None, head=None):
    """The marker empties in the collection, {landmark: object}; only head's when given."""
    collection = collection or find_collection()
    if collection is None:
        return {}
    return {obj[TAG]: obj for obj in collection.objects if is_marker(obj) and _marks(obj, head)}


def _in_tree(parent, collection):
    return any(child == collection or _in_tree(child, collection) for child in parent.children)


def _ensure_collection(scene):
    collection = find_collection()
    if collection is None:
        collection = bpy.data.collections.new(COLLECTION_NAME)
    if not _in_tree(scene.collection, collection):
        scene.collection.children.link(collection)
    return collection


def remove_markers(collection=None, head=None):
    """Deletes the marker empties (only those; only head's when given); returns how many.
    The collection goes too once nothing is left in it."""
    collection = collection or find_collection()
    found = list(markers(collection, head).values())
    for obj in found:
        bpy.data.objects.remove(obj, do_unlink=True)
    if collection is not None and not collection.objects and not collection.children and head is not None:
        bpy.data.collections.remove(collection)
    return len(found)


def write_markers(scene, points, source_name="", size=1.0, confidences=None, head=None):
    """Replaces the markers (head's, when given) by one empty per landmark in
    points {name: world xyz}. Names whose point is None get no marker.
    size is the empties' display size. Returns {landmark: empty}.
    """
    remove_markers(find_collection(), head)
    collection = _ensure_collection(scene)
    made = {}
    for name, xyz in points.items():
        if xyz is None:
            continue
        empty = bpy.data.objects.new(marker_name(name), None)
        empty.empty_display_type = 'SPHERE'
        empty.empty_display_size = size
        empty.location = Vector(xyz)
        empty[TAG] = name
        empty[SOURCE] = source_name
        if head is not None:
            empty[HEAD] = head
        if confidences and confidences.get(name) is not None:
            empty["facerig_confidence"] = float(confidences[name])
        collection.objects.link(empty)
        made[name] = empty
    return made


def read_markers(collection=None, head=None):
    """{landmark: world position (x, y, z)} from the markers, for rebuilding after edits."""
    bpy.context.view_layer.update()   # a marker just made or moved has a stale matrix_world
    return {name: tuple(obj.matrix_world.translation) for name, obj in markers(collection, head).items()}


def _display_size(points):
    """4 % of the outer eye corners' distance (else of the points' spread)."""
    a, b = points.get("eye_outer_L"), points.get("eye_outer_R")
    if a is not None and b is not None:
        d = float(np.linalg.norm(np.subtract(a, b)))
    else:
        found = np.array([p for p in points.values() if p is not None])
        d = float(np.ptp(found, axis=0).max()) / 3.0 if len(found) > 1 else 1.0
    return max(d * 0.04, 1e-6)


def mark_landmarks(scene, head, landmarks):
    """Replaces head's markers by landmarks {name: {"xyz" (head's local space),
    optional "confidence", "how"} or None}; returns {landmark: empty}."""
    m = np.array(head.matrix_world, dtype=np.float64).reshape(4, 4)
    points = {n: (None if lm is None else tuple(m[:3, :3] @ np.asarray(lm["xyz"], dtype=np.float64) + m[:3, 3]))
              for n, lm in landmarks.items()}
    confidences = {n: lm["confidence"] for n, lm in landmarks.items() if lm and lm.get("confidence") is not None}
    made = write_markers(scene, points, source_name=head.name, size=_display_size(points),
                         confidences=confidences, head=head)
    for name, empty in made.items():
        if landmarks[name].get("how"):
            empty["facerig_how"] = landmarks[name]["how"]
    return made
