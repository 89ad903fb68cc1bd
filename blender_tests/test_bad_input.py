"""Bad input gives clear errors, no crash, and leaves the scene as it was."""
import math
import unittest

import bpy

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


if __name__ == "__main__":
    unittest.main()
