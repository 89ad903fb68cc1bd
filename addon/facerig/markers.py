"""Landmark markers: one empty per landmark in the "FaceRig Landmarks" collection.

Markers are empties named FaceRig_<landmark>, parented to nothing, at world
positions, tagged with the custom property "facerig_landmark" (the landmark
name). Only tagged empties are ever removed, so the user's own objects stay
untouched, even ones put into the collection or sharing a marker's name.
"""
import bpy
from mathutils import Vector

COLLECTION_NAME = "FaceRig Landmarks"
PREFIX = "FaceRig_"
TAG = "facerig_landmark"
SOURCE = "facerig_source"


def marker_name(landmark):
    return PREFIX + landmark


def is_marker(obj):
    return obj.type == 'EMPTY' and TAG in obj.keys()


def find_collection():
    return bpy.data.collections.get(COLLECTION_NAME)


def markers(collection=None):
    """The marker empties in the collection, {landmark: object}."""
    collection = collection or find_collection()
    if collection is None:
        return {}
    return {obj[TAG]: obj for obj in collection.objects if is_marker(obj)}


def _in_tree(parent, collection):
    return any(child == collection or _in_tree(child, collection) for child in parent.children)


def _ensure_collection(scene):
    collection = find_collection()
    if collection is None:
        collection = bpy.data.collections.new(COLLECTION_NAME)
    if not _in_tree(scene.collection, collection):
        scene.collection.children.link(collection)
    return collection


def remove_markers(collection=None):
    """Deletes the marker empties (only those) from the collection; returns how many."""
    found = list(markers(collection).values())
    for obj in found:
        bpy.data.objects.remove(obj, do_unlink=True)
    return len(found)


def write_markers(scene, points, source_name="", size=1.0, confidences=None):
    """Replaces the markers by one empty per landmark in points {name: world xyz}.

    Names whose point is None get no marker. size is the empties' display size.
    Returns {landmark: empty}.
    """
    collection = _ensure_collection(scene)
    remove_markers(collection)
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
        if confidences and confidences.get(name) is not None:
            empty["facerig_confidence"] = float(confidences[name])
        collection.objects.link(empty)
        made[name] = empty
    return made


def read_markers(collection=None):
    """{landmark: world position (x, y, z)} from the markers, for rebuilding after edits."""
    return {name: tuple(obj.matrix_world.translation) for name, obj in markers(collection).items()}
