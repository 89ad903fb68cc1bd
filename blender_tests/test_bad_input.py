"""Bad input gives clear errors, no crash, and leaves the scene as it was;
odd heads (other polygons, scales, flipped normals, no colour, broken
topology, two heads in one mesh) rig as the clean one does."""
import math
import unittest

import bmesh
import bpy
import numpy as np
from mathutils import Matrix, Vector

import helpers
from facerig import api, markers, operators
from facerig.errors import FaceRigError


class ClearMessages:
    """A fresh scene per test, and what a message for users must be."""

    def setUp(self):
        helpers.fresh_scene()

    def assert_clear_message(self, message, *words):
        print("\n  message: %s" % message)
        self.assertTrue(message.strip())
        self.assertNotIn("Traceback", message)
        self.assertTrue(any(w in message.lower() for w in words), "%r mentions none of %s" % (message, words))


class BadInputTest(ClearMessages, unittest.TestCase):

    def assert_refused(self, obj, *words):
        """api.detect_landmarks(obj) raises FaceRigError saying one of `words`."""
        with self.assertRaises(FaceRigError) as caught:
            api.detect_landmarks(obj)
        self.assert_clear_message(str(caught.exception), *words)

    def test_cube_is_not_a_face(self):
        bpy.ops.mesh.primitive_cube_add()
        cube = bpy.context.active_object
        before = helpers.scene_state()
        with self.assertRaises(FaceRigError) as caught:
            api.detect_landmarks(cube)
        self.assertIsInstance(caught.exception, ValueError)
        self.assert_clear_message(str(caught.exception), "face", "head")
        self.assertEqual(helpers.scene_state(), before)
        self.assertFalse(any(o.name.startswith("FaceRig_") for o in bpy.data.objects))

    def test_empty_mesh(self):
        obj = bpy.data.objects.new("Nothing", bpy.data.meshes.new("Nothing"))
        bpy.context.scene.collection.objects.link(obj)
        self.assert_refused(obj, "empty", "no vertices")

    def test_loose_vertices_only(self):
        mesh = bpy.data.meshes.new("Dots")
        mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [])
        obj = bpy.data.objects.new("Dots", mesh)
        bpy.context.scene.collection.objects.link(obj)
        self.assert_refused(obj, "no faces")

    def test_not_a_mesh(self):
        obj = bpy.data.objects.new("JustAnEmpty", None)
        bpy.context.scene.collection.objects.link(obj)
        self.assert_refused(obj, "not a mesh")

    def test_bad_hint(self):
        bpy.ops.mesh.primitive_cube_add()
        with self.assertRaises(FaceRigError):
            api.detect_landmarks(bpy.context.active_object, up=(0, 1))

    def test_operator_on_cube_reports_and_cancels(self):
        bpy.ops.mesh.primitive_cube_add()
        cube = bpy.context.active_object
        before = helpers.scene_state()
        # bpy.ops turns an operator's ERROR report into a RuntimeError
        with self.assertRaises(RuntimeError) as caught:
            bpy.ops.facerig.detect_landmarks()
        self.assert_clear_message(str(caught.exception), "face", "head")
        self.assertEqual(helpers.scene_state(), before)
        self.assertIsNone(bpy.data.collections.get(markers.COLLECTION_NAME))

        # the same through execute(), to see its return value and report
        class Stand_in:
            reports = []

            def report(self, kind, message):
                self.reports.append((kind, message))
        me = Stand_in()
        self.assertEqual(operators.FACERIG_OT_detect_landmarks.execute(me, bpy.context), {'CANCELLED'})
        self.assertEqual(me.reports[0][0], {'ERROR'})
        self.assertIn(cube.name, me.reports[0][1])
        self.assertEqual(helpers.scene_state(), before)



def _mesh_object(name, vertices, edges=(), faces=()):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(list(vertices), list(edges), list(faces))
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _primitive(add):
    def make():
        add()
        return bpy.context.active_object
    return make


def _sample_head_with(change):
    def make():
        head = helpers.import_obj(helpers.sample_head()[0])
        change(head)
        return head
    return make


def _nan(head):
    head.data.vertices[100].co.x = math.nan


def _shared(head):
    twin = head.copy()
    bpy.context.scene.collection.objects.link(twin)


# What Auto-rig face must say for each bad head: (case, make the object,
# options, words one of which the message must contain).
AUTO_RIG_CASES = (
    ("empty mesh", lambda: _mesh_object("Nothing", []), {}, ("empty",)),
    ("loose vertices", lambda: _mesh_object("Dots", [(0, 0, 0), (1, 0, 0), (0, 1, 0)]), {}, ("no faces",)),
    ("only edges", lambda: _mesh_object("Wire", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1), (1, 2)]), {},
     ("no faces",)),
    ("one triangle", lambda: _mesh_object("Tri", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], faces=[(0, 1, 2)]), {},
     ("too small",)),
    ("cube", _primitive(bpy.ops.mesh.primitive_cube_add), {}, ("too small", "face", "head")),
    ("sphere", _primitive(lambda: bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32)), {},
     ("face", "nose")),
    ("the monkey", _primitive(bpy.ops.mesh.primitive_monkey_add), {}, ("face",)),
    ("NaN coordinate", _sample_head_with(_nan), {}, ("nan", "non-finite")),
    ("shared mesh", _sample_head_with(_shared), {}, ("single user",)),
    ("unknown option", _sample_head_with(lambda head: None), {"arkit": True}, ("unknown option",)),
    ("bad blink steps", _sample_head_with(lambda head: None), {"blink_steps": 0}, ("blink_steps",)),
    ("not a mesh", lambda: bpy.data.objects.new("JustAnEmpty", None), {}, ("not a mesh",)),
)


class AutoRigBadInputTest(ClearMessages, unittest.TestCase):
    def test_each_case_is_refused_and_changes_nothing(self):
        for case, make, options, words in AUTO_RIG_CASES:
            with self.subTest(case=case):
                helpers.fresh_scene()
                obj = make()
                names = helpers.data_names()
                snapshot = helpers.head_snapshot(obj) if obj.type == 'MESH' else None
                with self.assertRaises(FaceRigError) as caught:
                    api.auto_rig(obj, **options)
                self.assert_clear_message(str(caught.exception), *words)
                self.assertEqual(helpers.data_names(), names)
                if snapshot is not None:
                    self.assertEqual(helpers.head_snapshot(obj), snapshot)

    def test_the_operator_reports_and_cancels(self):
        bpy.ops.mesh.primitive_cube_add()
        names = helpers.data_names()
        with self.assertRaises(RuntimeError) as caught:   # an operator's ERROR report, in background mode
            bpy.ops.facerig.auto_rig()
        self.assert_clear_message(str(caught.exception), "cube")
        self.assertEqual(helpers.data_names(), names)

    def test_rebuild_and_remove_without_a_rig(self):
        bpy.ops.mesh.primitive_cube_add()
        cube = bpy.context.active_object
        self.assertFalse(bpy.ops.facerig.rebuild_rig.poll())
        with self.assertRaises(FaceRigError) as caught:
            api.rebuild(cube)
        self.assert_clear_message(str(caught.exception), "no face rig")
        self.assertFalse(api.remove(cube))


# ---- odd heads that must rig as the clean one does ----------------------------
#
# Each case changes a copy of the sample head (imported once per class) and
# says what auto_rig must give: the landmarks of the clean head rigged with
# the same options, in the head's own (local) space, within a tolerance in
# inter-ocular distances (IOD). The tolerances are what the cases measure
# today with a little room, so a regression fails them. Not here, as
# test_autorig.py has them: the user's own shape keys, vertex groups and a
# Subdivision modifier (UserDataTest) and a head lying down or moved
# (TransformedHeadTest).

# The clean head's rigs the cases are held to, by the options they were made with.
CLEAN_RIGS = {"as is": {}, "no colour": {"use_colour": False}, "own axes": {"use_axis_hint": False}}


class Sample:
    """The imported sample head, the landmarks of its clean rigs and its head frame."""

    def __init__(self, head):
        self.head = head
        self.clean = {name: self._rig_a_copy(options) for name, options in CLEAN_RIGS.items()}
        self.frame = self.clean["as is"][1]

    def _rig_a_copy(self, options):
        obj = _copy_of(self.head)
        api.auto_rig(obj, **options)
        landmarks = _detected(obj)
        frame = {k: np.asarray(v) for k, v in api.rig_info(obj)["detection"]["frame"].items()
                 if isinstance(v, (list, float))}
        api.remove(obj)
        _delete(obj)
        return landmarks, frame

    def landmarks(self, rig):
        return self.clean[rig][0]

    def on_back(self, point):
        """On the back of the skull, above the nose: away from every
        landmark, where damage goes (as in native/tests/test_bad_input.cpp)."""
        f = self.frame
        d = (np.asarray(point) - f["nose_tip"]) / f["width"]
        return d @ f["front"] < -0.75 and d @ f["up"] > 0.1


def _copy_of(head):
    """A copy of the head with its own mesh (materials shared), in the scene."""
    obj = head.copy()
    obj.data = head.data.copy()
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _delete(obj):
    mesh = obj.data
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(mesh)


def _detected(obj):
    """{name: (3,) local position or None}: the landmarks the head's rig
    was placed from, as detected (the record keeps no estimated ones)."""
    return {n: None if lm is None else np.asarray(lm["xyz"])
            for n, lm in api.rig_info(obj)["detection"]["landmarks"].items()}


# -- making the odd heads ---------------------------------------------------------

def _copy_with(change):
    """make(sample): a copy of the sample head changed by change(copy, sample)."""
    def make(sample):
        obj = _copy_of(sample.head)
        change(obj, sample)
        bpy.context.view_layer.update()
        return obj
    return make


def _bmesh(change):
    """A change made by change(bm, sample) on the head's mesh through bmesh."""
    def apply(obj, sample):
        bm = bmesh.new()
        bm.from_mesh(obj.data)
        change(bm, sample)
        bm.to_mesh(obj.data)
        bm.free()
        obj.data.update()
        counts = np.bincount([len(p.vertices) for p in obj.data.polygons])
        print("    %d vertices; polygons by corners: %s" % (
            len(obj.data.vertices), ", ".join("%d: %d" % (k, c) for k, c in enumerate(counts) if c)))
    return apply


def _retriangulated_quads(bm, sample):
    # Blender splits each quad along one diagonal for the core; triangulated
    # and joined again, the quads are split along the other.
    bmesh.ops.triangulate(bm, faces=bm.faces[:])
    bmesh.ops.join_triangles(bm, faces=bm.faces[:], angle_face_threshold=math.radians(40),
                             angle_shape_threshold=math.radians(40))


def _hexagons(bm, sample):
    # Two quads become a hexagon when the edge between them goes; no quad
    # gives two edges, so no bigger polygons grow.
    taken, edges = set(), []
    for edge in bm.edges[:][::3]:
        faces = edge.link_faces
        if len(faces) == 2 and all(len(f.verts) == 4 and f not in taken for f in faces):
            taken.update(faces)
            edges.append(edge)
    bmesh.ops.dissolve_edges(bm, edges=edges, use_verts=False)


def _scale_vertices(factor):
    def apply(obj, sample):
        co = helpers.collection_values(obj.data.vertices, "co", 3)
        obj.data.vertices.foreach_set("co", co * factor)
        obj.data.update()
    return apply


def _object_scale(factor):
    def apply(obj, sample):
        obj.scale = (factor, factor, factor)
    return apply


def _turned(axis):
    """The head (stood up by the importer's 90 degrees about X) turned 15
    degrees more about a world axis."""
    def apply(obj, sample):
        obj.matrix_world = Matrix.Rotation(math.radians(15), 4, axis) @ obj.matrix_world
    return apply


def _reverse_every(step):
    return _bmesh(lambda bm, sample: bmesh.ops.reverse_faces(bm, faces=bm.faces[:][::step]))


def _no_uvs(obj, sample):
    while obj.data.uv_layers:
        obj.data.uv_layers.remove(obj.data.uv_layers[0])


def _own_image_nodes(obj):
    """The image nodes of the head's own copies of its materials (the
    sample's stay as they are)."""
    nodes = []
    for i, material in enumerate(obj.data.materials):
        obj.data.materials[i] = material = material.copy()
        nodes += [n for n in material.node_tree.nodes if n.type == 'TEX_IMAGE']
    return nodes


def _remove_image_nodes(obj, sample):
    for node in _own_image_nodes(obj):
        node.id_data.nodes.remove(node)


def _missing_image_file(obj, sample):
    for node in _own_image_nodes(obj):
        node.image = node.image.copy()
        node.image.filepath = "//not_there.png"
        node.image.reload()


def _one_texel_image(obj, sample):
    image = bpy.data.images.new("one_texel", 1, 1)
    image.pixels[:] = (0.8, 0.6, 0.5, 1.0)   # skin colour all over: nothing tells lips or brows
    for node in _own_image_nodes(obj):
        node.image = image


def _triangle_soup(bm, sample):
    bmesh.ops.split_edges(bm, edges=bm.edges[:])   # every face its own vertices


def _first_edge(bm, face):
    """((vertex, uv), (vertex, uv)) of the face's first edge."""
    layer = bm.loops.layers.uv.active   # new corners get UVs too, else they would sample the image at (0, 0)
    return tuple((loop.vert, loop[layer].uv.copy()) for loop in face.loops[:2])


def _add_face(bm, corners):
    """A face on (vertex, uv) corners."""
    face = bm.faces.new([v for v, _ in corners])
    layer = bm.loops.layers.uv.active
    for loop, (_, uv) in zip(face.loops, corners):
        loop[layer].uv = uv


def _zero_area_faces(where):
    """Every 20th face gets a triangle of no area on its first edge: corner,
    a new vertex where(a, b) on the edge, the other corner."""
    def apply(bm, sample):
        for face in bm.faces[:][::20]:
            (a, ua), (b, ub) = _first_edge(bm, face)
            _add_face(bm, [(a, ua), (bm.verts.new(where(a.co, b.co)), where(ua, ub)), (b, ub)])
    return _bmesh(apply)


def _duplicate_faces(obj, sample):
    # bmesh refuses a face that exists already, the Mesh API does not:
    # every 10th polygon once more, with its corners' UVs and its material.
    mesh = obj.data
    copies = [(list(p.loop_indices), p.material_index) for p in mesh.polygons[:][::10]]
    loop, first = len(mesh.loops), len(mesh.polygons)
    mesh.loops.add(sum(len(loops) for loops, _ in copies))
    mesh.polygons.add(len(copies))
    for polygon, (loops, material) in zip(mesh.polygons[first:], copies):
        polygon.loop_start, polygon.loop_total, polygon.material_index = loop, len(loops), material
        for source in loops:
            mesh.loops[loop].vertex_index = mesh.loops[source].vertex_index
            for layer in mesh.uv_layers:
                layer.data[loop].uv = layer.data[source].uv
            loop += 1
    mesh.update(calc_edges=True)
    print("    %d polygons, %d of them twice" % (len(mesh.polygons), len(copies)))


def _back_faces(bm, sample, step):
    return [f for f in bm.faces[:][::step] if sample.on_back(f.calc_center_median())]


def _fins(bm, sample):
    # A third face on edges of the back of the head, hanging inwards.
    inwards = Vector(-0.02 * sample.frame["width"] * sample.frame["front"])
    for face in _back_faces(bm, sample, 7):
        (a, ua), (b, ub) = _first_edge(bm, face)
        _add_face(bm, [(a, ua), (b, ub), (bm.verts.new((a.co + b.co) / 2 + inwards), (ua + ub) / 2)])


def _holes(bm, sample):
    bmesh.ops.delete(bm, geom=_back_faces(bm, sample, 3), context='FACES_ONLY')


def _second_head(bm, sample):
    made = bmesh.ops.duplicate(bm, geom=bm.verts[:] + bm.edges[:] + bm.faces[:])["geom"]
    bmesh.ops.translate(bm, vec=_second_head_shift(sample),
                        verts=[g for g in made if isinstance(g, bmesh.types.BMVert)])


def _second_head_shift(sample):
    """Where the second head is: 1.5 head widths to the first one's left, not touching."""
    return 1.5 * sample.frame["width"] * sample.frame["left"]


# -- what the odd heads must give ----------------------------------------------------

def _worst_error(test, found, reference, tolerance, names):
    """Asserts each of `names` is found within `tolerance` IODs of the
    reference's, or missing where the reference's is; prints the worst."""
    test.assertEqual([n for n in names if found[n] is None], [n for n in names if reference[n] is None],
                     "the landmarks missing")
    errors = helpers.landmark_errors(found, {n: p for n, p in reference.items() if p is not None}, names)
    worst = max(errors, key=errors.get)
    print("    worst landmark: %s, %.3g %% IOD off the clean head's (tolerance %.3g %%)"
          % (worst, 100 * errors[worst], 100 * tolerance))
    too_far = {n: "%.3g %%" % (100 * e) for n, e in errors.items() if e > tolerance}
    if too_far:
        test.fail("off the clean head's by more than %.3g %% IOD: %s" % (100 * tolerance, too_far))


def like_clean(tolerance, scale=1.0, rig="as is"):
    """The 21 landmarks as the clean head's `rig` (times scale), missing where its are."""
    def check(test, obj, summary, sample):
        scaled = {n: None if p is None else scale * p for n, p in sample.landmarks(rig).items()}
        _worst_error(test, _detected(obj), scaled, tolerance, helpers.GEOMETRIC_NAMES + helpers.TEXTURE_NAMES)
    return check


def without_colour(tolerance, note=None):
    """The shape landmarks as the clean head's without colour; the texture
    ones missing, each with a reason; `note` among the rig's notes."""
    def check(test, obj, summary, sample):
        found = _detected(obj)
        _worst_error(test, found, sample.landmarks("no colour"), tolerance, helpers.GEOMETRIC_NAMES)
        for name in helpers.TEXTURE_NAMES:
            test.assertIsNone(found[name], name)
            test.assertTrue(summary["reasons"].get(name), name)
        print("    %s: %s" % (helpers.TEXTURE_NAMES[0], summary["reasons"][helpers.TEXTURE_NAMES[0]]))
        if note is not None:
            test.assertTrue(any(note in n for n in summary["notes"]), summary["notes"])
    return check


def one_head_of_two(tolerance):
    """One head's landmarks, all on the same copy (the one the nose tip is on)."""
    def check(test, obj, summary, sample):
        found, clean, shift = _detected(obj), sample.landmarks("as is"), _second_head_shift(sample)
        second = (np.linalg.norm(found["nose_tip"] - clean["nose_tip"] - shift)
                  < np.linalg.norm(found["nose_tip"] - clean["nose_tip"]))
        print("    rigged the %s head" % ("second" if second else "first"))
        moved = {n: None if p is None else p + second * shift for n, p in clean.items()}
        _worst_error(test, found, moved, tolerance, helpers.GEOMETRIC_NAMES + helpers.TEXTURE_NAMES)
    return check


def _midpoint(a, b):
    return (a + b) / 2


# What Auto-rig face must give for each odd head: (case, make the object from
# the sample, options, what its landmarks must be). A different split of the
# quads changes the surface the core sees, and fins add to it, so the
# landmarks move with them.
ODD_HEAD_CASES = (
    ("quads split along the other diagonal", _copy_with(_bmesh(_retriangulated_quads)), {}, like_clean(0.08)),
    # Blender splits a hexagon with corners on straight grid lines into
    # slivers (389 on this head flatter than 1e-3); the eye's margins then
    # folded in pieces the slit did not join (until session 14's ring pieces).
    ("hexagons", _copy_with(_bmesh(_hexagons)), {}, like_clean(0.08)),
    ("object scale 1e-4", _copy_with(_object_scale(1e-4)), {}, like_clean(1e-9)),
    ("object scale 1e4", _copy_with(_object_scale(1e4)), {}, like_clean(1e-9)),
    ("mesh scaled 1e-4", _copy_with(_scale_vertices(1e-4)), {}, like_clean(1e-6, scale=1e-4)),
    ("mesh scaled 1e4", _copy_with(_scale_vertices(1e4)), {}, like_clean(1e-6, scale=1e4)),
    ("leaning 15 degrees: Blender's axes no hint", _copy_with(_turned('Y')), {}, like_clean(1e-9, rig="own axes")),
    ("nodding 15 degrees: Blender's axes no hint", _copy_with(_turned('X')), {}, like_clean(1e-9, rig="own axes")),
    ("all normals flipped", _copy_with(_reverse_every(1)), {}, like_clean(1e-9)),
    ("every other face flipped", _copy_with(_reverse_every(2)), {}, like_clean(1e-9)),
    ("no UV layers", _copy_with(_no_uvs), {}, without_colour(1e-9)),
    ("UVs but no image", _copy_with(_remove_image_nodes), {}, without_colour(1e-9)),
    ("image file missing", _copy_with(_missing_image_file), {}, without_colour(1e-9, note="no pixels")),
    ("1x1 image", _copy_with(_one_texel_image), {}, without_colour(1e-9)),
    ("triangle soup", _copy_with(_bmesh(_triangle_soup)), {}, like_clean(1e-9)),
    ("zero-area faces, a corner doubled", _copy_with(_zero_area_faces(lambda a, b: a.copy())), {}, like_clean(1e-9)),
    ("zero-area faces, a midpoint on the edge", _copy_with(_zero_area_faces(_midpoint)), {}, like_clean(1e-9)),
    ("duplicate faces", _copy_with(_duplicate_faces), {}, like_clean(1e-9)),
    ("fins on the back", _copy_with(_bmesh(_fins)), {}, like_clean(0.08)),
    ("holes in the back", _copy_with(_bmesh(_holes)), {}, like_clean(1e-9)),
    ("two heads in one mesh", _copy_with(_bmesh(_second_head)), {}, one_head_of_two(1e-9)),
)


class AutoRigOddHeadTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        helpers.fresh_scene()
        cls.sample = Sample(helpers.import_obj(helpers.sample_head()[0]))

    def test_each_case_rigs_like_the_clean_head_and_comes_off_clean(self):
        for case, make, options, check in ODD_HEAD_CASES:
            with self.subTest(case=case):
                print("\n  %s:" % case)
                obj = make(self.sample)
                try:
                    self.rig_check_remove(obj, options, check)
                finally:   # a failed case leaves nothing behind for the next
                    api.remove(obj)
                    _delete(obj)

    def rig_check_remove(self, obj, options, check):
        snapshot, names = helpers.head_snapshot(obj), helpers.data_names()
        check(self, obj, api.auto_rig(obj, **options), self.sample)
        api.remove(obj)
        self.assertEqual(helpers.head_snapshot(obj), snapshot)
        self.assertEqual(helpers.data_names(), names)


if __name__ == "__main__":
    unittest.main()
