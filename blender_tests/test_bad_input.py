"""Bad input gives clear errors, no crash, and leaves the scene as it was."""
import unittest

import bpy

import helpers
from facerig import api, markers, operators
from facerig.errors import FaceRigError


class BadInputTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()

    def assert_clear_message(self, message, *words):
        print("\n  message: %s" % message)
        self.assertTrue(message.strip())
        self.assertNotIn("Traceback", message)
        self.assertTrue(any(w in message.lower() for w in words), "%r mentions none of %s" % (message, words))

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


if __name__ == "__main__":
    unittest.main()
