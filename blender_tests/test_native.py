"""The native module loads inside Blender, for Blender's Python; the add-on registers."""
import os
import sys
import sysconfig
import tempfile
import unittest

import bpy

import helpers
from facerig import api, native


class NativeModuleTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()

    def test_imports(self):
        self.assertTrue(native.available(), native.diagnosis())
        module = native.get()
        self.assertTrue(hasattr(module, "detect_landmarks"))
        self.assertTrue(issubclass(module.InputError, ValueError))

    def test_file_matches_blenders_python(self):
        module = native.get()
        name = os.path.basename(module.__file__)
        self.assertEqual(name, "facerig_native" + sysconfig.get_config_var("EXT_SUFFIX"))
        self.assertIn("cpython-%d%d" % sys.version_info[:2], name)
        print("\n  loaded %s into Python %d.%d" % (module.__file__, *sys.version_info[:2]))

    def test_landmark_names(self):
        names = api.landmark_names()
        self.assertEqual(len(names), 21)
        for name in helpers.GEOMETRIC_NAMES:
            self.assertIn(name, names)

    def test_diagnosis_when_missing(self):
        with tempfile.TemporaryDirectory() as empty, tempfile.TemporaryDirectory() as other:
            open(os.path.join(other, "facerig_native.cpython-27-x86_64-linux-gnu.so"), "w").close()
            module, text = native.find_and_load([("first", empty), ("second", other)])
        self.assertIsNone(module)
        self.assertIn("%d.%d" % sys.version_info[:2], text)
        self.assertIn(native.expected_filename(), text)
        self.assertIn(empty, text)
        self.assertIn("built for another Python", text)
        self.assertNotIn("Traceback", text)

    def test_search_order(self):
        labels = [label for label, _ in native.search_dirs()]
        self.assertEqual(labels[0], "add-on folder")
        self.assertEqual(labels[-1], "repository build")


class AddonRegistrationTest(unittest.TestCase):
    def test_register_unregister(self):
        import facerig
        helpers.fresh_scene()
        self.assertIn("blender", facerig.bl_info)
        self.assertTrue(hasattr(bpy.types, "FACERIG_OT_detect_landmarks"))
        self.assertTrue(hasattr(bpy.types, "FACERIG_PT_main"))
        facerig.unregister()
        self.assertFalse(hasattr(bpy.types, "FACERIG_OT_detect_landmarks"))
        facerig.register()
        facerig.register()   # idempotent
        self.assertTrue(hasattr(bpy.types, "FACERIG_OT_detect_landmarks"))

    def test_poll_explains(self):
        helpers.fresh_scene()
        self.assertFalse(bpy.ops.facerig.detect_landmarks.poll())   # no active object
        lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", 'POINT'))
        bpy.context.scene.collection.objects.link(lamp)
        bpy.context.view_layer.objects.active = lamp
        self.assertFalse(bpy.ops.facerig.detect_landmarks.poll())   # not a mesh


class PanelTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()

    def draw(self):
        from facerig import panels
        stand_in = type("PanelStandIn", (), {})()
        stand_in.layout = helpers.RecordingLayout()
        panels.FACERIG_PT_main.draw(stand_in, bpy.context)
        return stand_in.layout

    def test_draws_the_button(self):
        layout = self.draw()
        self.assertEqual(layout.operators, ["facerig.auto_rig", "facerig.rebuild_rig", "facerig.remove_rig",
                                            "facerig.detect_landmarks"])

    def test_draws_the_diagnosis_when_the_module_is_missing(self):
        saved = native.available, native.diagnosis
        native.available = lambda: False
        native.diagnosis = lambda: "The Face Rig native module is not available.\nline two"
        try:
            layout = self.draw()
        finally:
            native.available, native.diagnosis = saved
        self.assertEqual(layout.operators, [])
        self.assertIn("line two", layout.labels)


if __name__ == "__main__":
    unittest.main()
