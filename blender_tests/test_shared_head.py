"""Detection on a real scan from ../shared (skipped when ../shared is absent)."""
import unittest

import bpy
import numpy as np

import helpers
from facerig import api

NOSE_TOLERANCE = 0.03
POINT_TOLERANCE = 0.30   # a loose tripwire for a real scan
EAR_TOLERANCE = 0.12     # the product's bar for every point
MOUTH_CORNERS = ("mouth_corner_L", "mouth_corner_R")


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

    def detected_errors(self, obj_path, ref_path, names):
        """The named landmarks' errors (/ IOD) as detected on the head at
        obj_path in a fresh scene, printed."""
        helpers.fresh_scene()
        head = helpers.import_obj(obj_path)
        found = helpers.world_landmarks(api.detect_landmarks(head), head)
        errors = helpers.landmark_errors(found, helpers.reference_points(ref_path), names)
        helpers.print_errors(obj_path, errors)
        return errors

    def assert_all_within(self, obj_path, errors, tolerance):
        for name, e in errors.items():
            self.assertIsNotNone(e, "%s %s" % (obj_path, name))
            self.assertLess(e, tolerance, "%s %s" % (obj_path, name))

    def test_ear_roots_of_large_ears(self):
        # ICT 1002's and 1018's skulls bulge behind their large ears enough to
        # join the ear's patch above the helix; the root, at the ear's
        # mid-height, was found 12-18 % IOD too high.
        for obj_path, ref_path in helpers.ict_heads((1002, 1018)):
            errors = self.detected_errors(obj_path, ref_path, ("ear_root_L", "ear_root_R"))
            self.assert_all_within(obj_path, errors, EAR_TOLERANCE)

    def test_lips_as_far_forward_as_the_nose(self):
        # ICT 7514's lips stand as far forward as its nose: the frame's front
        # was found 22 degrees down, the nose tip on the lips (54 % IOD off)
        # and every landmark with it (20 % IOD on average). 8210's lower lip
        # stands further forward than its nose and out of the face a little
        # more: the nose tip went onto it (46 % IOD off), and its smile and
        # disgust moved nothing. 10139's, seen from 30 degrees below, stands
        # out more than its nose seen from the front (60 % IOD off).
        for obj_path, ref_path in helpers.ict_heads((7514, 8210, 10139)):
            errors = self.detected_errors(obj_path, ref_path, ("nose_tip", "eye_outer_L", "eye_outer_R",
                                                               "mouth_corner_L", "mouth_corner_R"))
            self.assertLess(errors["nose_tip"], NOSE_TOLERANCE, obj_path)
            self.assert_all_within(obj_path, errors, EAR_TOLERANCE)

    def test_mouth_line_in_pieces(self):
        # ICT 7607's mouth line folds in pieces along one line; the piece
        # that crosses the midline alone put the left corner 12.5 % IOD
        # inwards (and the lower lip centre 16.7 % off with it).
        for obj_path, ref_path in helpers.ict_heads((7607,)):
            self.assert_all_within(obj_path, self.detected_errors(obj_path, ref_path, MOUTH_CORNERS), 0.08)

    def test_mouth_line_in_halves_by_shape_alone(self):
        # Untextured, ICT 10170's and 10191's mouth lines come in two halves,
        # and the upper lip's rim, which crosses the midline, took a corner
        # 24-27 % IOD in and up (the lips' colour mends it where there is a
        # texture).
        for obj_path, ref_path in helpers.ict_heads((10170, 10191), texture=False):
            errors = self.detected_errors(obj_path, ref_path, MOUTH_CORNERS)
            self.assert_all_within(obj_path, errors, EAR_TOLERANCE)

    def test_noisy_head_is_searched_smoothed(self):
        # Noise of a fifth of ICT's median edge made the dense skin round the
        # eyes fold everywhere: the outer corners ran 8-18 % IOD out along
        # the temple. The rig says the surface was searched smoothed.
        for obj_path, ref_path in helpers.ict_heads((7005,)):
            head = helpers.import_obj(obj_path)
            co = helpers.collection_values(head.data.vertices, "co", 3, np.float64).reshape(-1, 3)
            size = np.linalg.norm(co.max(axis=0) - co.min(axis=0))
            noisy = co + np.random.default_rng(1).normal(0.0, 1e-3 * size, co.shape)
            head.data.vertices.foreach_set("co", noisy.astype(np.float32).ravel())
            head.data.update()
            found = helpers.world_landmarks(api.detect_landmarks(head), head)
            errors = helpers.landmark_errors(found, helpers.reference_points(ref_path), ("eye_outer_L", "eye_outer_R"))
            helpers.print_errors(obj_path + " with noise", errors)
            for name, e in errors.items():
                self.assertIsNotNone(e, name)
                self.assertLess(e, 0.08, name)
            notes = api.auto_rig(head)["notes"]
            self.assertTrue(any("the surface is noisy" in n for n in notes), notes)

    def detect_decimated(self, obj_path, ratio):
        """The head imported, decimated to `ratio` of its triangles (Blender's
        Decimate, collapse, applied) and detected: world landmarks."""
        helpers.fresh_scene()
        head = helpers.import_obj(obj_path)
        helpers.decimate(head, ratio)
        return helpers.world_landmarks(api.detect_landmarks(head), head)

    def test_decimated_heads_keep_their_eye_corners(self):
        # Decimated, an eye's margins fold in short pieces, the upper ones
        # above the lower, and the straight slit through the widest joined
        # none of them: outer corners 12.6 % IOD in on the sample head at a
        # quarter, 18.5 % on ICT 1000 at a quarter, 16.2 % on ICT 1004 at a half.
        sample_obj, sample_ref = helpers.sample_head()
        (ict_1000, ref_1000), (ict_1004, ref_1004) = helpers.ict_heads((1000, 1004))
        corners = ("eye_outer_L", "eye_outer_R", "eye_inner_L", "eye_inner_R")
        for obj_path, ref_path, ratio in ((sample_obj, sample_ref, 0.25), (ict_1000, ref_1000, 0.25),
                                          (ict_1004, ref_1004, 0.5)):
            found = self.detect_decimated(obj_path, ratio)
            errors = helpers.landmark_errors(found, helpers.reference_points(ref_path), corners)
            helpers.print_errors("%s at %g" % (obj_path, ratio), errors)
            for name, e in errors.items():
                self.assertIsNotNone(e, name)
                self.assertLess(e, 0.08, "%s at %g: %s" % (obj_path, ratio, name))


if __name__ == "__main__":
    unittest.main()
