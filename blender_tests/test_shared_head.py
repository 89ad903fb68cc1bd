"""Detection on a real scan from ../shared (skipped when ../shared is absent)."""
import unittest

import helpers
from facerig import api

NOSE_TOLERANCE = 0.03
POINT_TOLERANCE = 0.30   # a loose tripwire for a real scan


class SharedHeadTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()

    def test_lee_perry_smith(self):
        obj_path = helpers.shared_path("data", "lee_perry_smith", "lee_perry_smith.obj")
        ref_path = helpers.shared_path("data", "lee_perry_smith", "lee_perry_smith.landmarks.json")
        head = helpers.import_obj(obj_path)
        result = api.detect_landmarks(head)
        found = helpers.world_landmarks(result, head)
        ref = helpers.reference_points(ref_path)
        errors = helpers.landmark_errors(found, ref)
        helpers.print_errors("Lee Perry-Smith scan", errors)
        self.assertIsNotNone(found.get("nose_tip"))
        self.assertLess(errors["nose_tip"], NOSE_TOLERANCE)
        too_far = {n: ("missing" if e is None else "%.1f %%" % (100 * e))
                   for n, e in errors.items() if e is None or e > POINT_TOLERANCE}
        self.assertEqual(too_far, {})


if __name__ == "__main__":
    unittest.main()
