"""An object transform (rotation, scale, offset): world-space landmarks follow it."""
import math
import unittest

import bpy
import numpy as np
from mathutils import Matrix

import helpers
from facerig import api, markers

NOSE_TOLERANCE = 0.03
POINT_TOLERANCE = 0.15


class TransformedHeadTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()
        obj_path, ref_path = helpers.sample_head()
        self.head = helpers.import_obj(obj_path)
        self.local_before = api.detect_landmarks(self.head)
        # metres instead of centimetres, turned and tipped, moved away from the origin
        self.transform = (Matrix.Translation((0.3, -0.2, 1.5)) @ Matrix.Rotation(math.radians(35), 4, 'Z')
                          @ Matrix.Rotation(math.radians(-20), 4, 'X') @ Matrix.Scale(0.01, 4))
        self.head.matrix_world = self.transform @ self.head.matrix_world
        bpy.context.view_layer.update()
        self.ref = helpers.reference_points(ref_path, np.array(self.transform).reshape(4, 4))

    def check_points(self, found, title):
        errors = helpers.landmark_errors(found, self.ref)
        helpers.print_errors(title, errors)
        self.assertEqual([n for n in helpers.GEOMETRIC_NAMES if found.get(n) is None], [])
        self.assertLess(errors["nose_tip"], NOSE_TOLERANCE)
        too_far = {n: "%.1f %%" % (100 * e) for n, e in errors.items() if e > POINT_TOLERANCE}
        self.assertEqual(too_far, {})

    def test_world_space_follows_transform(self):
        result = api.detect_landmarks(self.head, use_world_space=True)
        self.assertEqual(result["space"], "world")
        self.check_points(helpers.world_landmarks(result), "transformed head, use_world_space=True")

    def test_local_space_ignores_transform(self):
        result = api.detect_landmarks(self.head)
        for name, lm in self.local_before["landmarks"].items():
            other = result["landmarks"][name]
            if lm is None:
                self.assertIsNone(other)
            else:
                np.testing.assert_allclose(other["xyz"], lm["xyz"], atol=1e-6)

    def test_operator_markers_follow_transform(self):
        bpy.context.view_layer.objects.active = self.head
        self.assertEqual(bpy.ops.facerig.detect_landmarks(), {'FINISHED'})
        bpy.context.view_layer.update()
        made = markers.markers()
        self.check_points({n: np.array(o.matrix_world.translation) for n, o in made.items()},
                          "transformed head, operator markers")


if __name__ == "__main__":
    unittest.main()
