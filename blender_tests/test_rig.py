"""The muscle rig through the bindings and the CLI: muscles, jaw, eyelids,
presets, and the rig checks of scripts/rig_checks.py (smile, mouth open,
surprise, anger, disgust, blink, nothing far away moves, no flips, mirror
symmetry) on the sample head and, when ../shared is there, on real heads."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import helpers
from facerig import native

sys.path.insert(0, os.path.join(helpers.ROOT, "scripts"))
import rig_checks  # noqa: E402

# Checks a head does not meet yet, each with the bound it must still keep
# (so a regression fails) and why. Everything else must pass outright.
# (ICT 7216's eyeSquintLeft, a sliver by the inner eye corner that a fifth
# of a blink turned over, was one until the lids' way was mended at every
# sixteenth of a blink.)
KNOWN_SHORTFALLS = {}

def check_head(test, path, symmetric=False, jitter=0.0, seed=1, with_blink=True, with_arkit=True):
    """Every check passes (with_blink: a blink on top of each expression too;
    with_arkit: every ARKit shape the add-on keys, eyeWide and eyeSquint's
    partial blink among them, folds nothing)."""
    head = rig_checks.Head(path, jitter=jitter, seed=seed, arkit=with_arkit)
    for r in rig_checks.run_checks(head, symmetric, with_blink, with_arkit):
        with test.subTest(head=head.name, check=r.check):
            known = KNOWN_SHORTFALLS.get((head.name, r.check))
            if known:
                test.assertLessEqual(r.value, known[0], "%s (%s): %s" % (r.check, known[1], r.detail))
            else:
                test.assertTrue(r.passed, "%s: %s" % (r.check, r.detail))
    return head


class SampleHeadRigTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.obj, _ = helpers.sample_head()
        cls.module = native.get()

    def test_checks(self):
        head = check_head(self, self.obj)
        self.assertEqual(len(head.rig.muscle_names), 39)
        self.assertTrue(all(len(f["vertices"]) > 0 for f in head.rig.fields()))

    def test_blink_closes_on_the_eyeball_and_jaw_holds_the_chin(self):
        head = rig_checks.Head(self.obj)
        for side in "LR":
            lid = head.rig.eyelid(side)
            self.assertEqual(lid["centre_from"], "eyeball part")
            self.assertGreater(len(lid["upper_rim"]), 3)
            open_gap = head.rig.eyelid_gap(head.rest, side)
            closed = head.rig.evaluate(head.rest, **{"blink_" + side: 1.0})
            self.assertLess(head.rig.eyelid_gap(closed, side), 0.15 * open_gap)
        jaw = head.rig.jaw
        weights = dict(zip(jaw["vertices"].tolist(), jaw["weights"].tolist()))
        self.assertGreater(weights.get(rig_checks.chin_vertex(head), 0.0), 0.99)
        for name in ("nose_tip", "eye_inner_L", "brow_outer_R"):
            self.assertNotIn(head.mark(name)["vertex"], weights, name)

    def test_cli_rig_and_pose_agree_with_the_module(self):
        head = rig_checks.Head(self.obj)
        with tempfile.TemporaryDirectory() as tmp:
            rig_path, posed = os.path.join(tmp, "rig.json"), os.path.join(tmp, "smile.obj")
            subprocess.run([helpers.FACERIG_CLI, "rig", self.obj, "-o", rig_path], check=True, capture_output=True)
            with open(rig_path) as f:
                doc = json.load(f)
            self.assertEqual(doc["format"], "facerig-rig")
            self.assertEqual(len(doc["muscles"]), 39)
            run = subprocess.run([helpers.FACERIG_CLI, "pose", self.obj, "--rig", rig_path, "--expression", "smile",
                                  "--set", "blink_L=1", "-o", posed], capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            got = self.module.read_obj(posed)["vertices"]
            rig = self.module.rig_from_json(open(rig_path).read(), head.rest, head.triangles)
            want = rig.evaluate(head.rest, controls=dict(head.presets["smile"], blink_L=1.0))
            self.assertLess(np.abs(got - want).max(), 1e-6 * head.iod)
            self.assertGreater(np.abs(got - head.rest).max(), 0.01 * head.iod)
            bad = subprocess.run([helpers.FACERIG_CLI, "pose", self.obj, "--rig", rig_path, "--set", "no_such=1",
                                  "-o", posed], capture_output=True, text=True)
            self.assertEqual(bad.returncode, 1)
            self.assertIn("no control named 'no_such'", bad.stderr)

    def test_the_rig_is_made_for_every_table_given(self):
        # The module takes a list of tables, the CLI --presets again and
        # again; the rig file lists each table's expressions it unfolded.
        def unfolded_for(doc):
            return {t["expression"] for t in doc["muscles_together"]}
        plain = unfolded_for(json.loads(rig_checks.Head(self.obj).rig.to_json()))
        both = unfolded_for(json.loads(rig_checks.Head(self.obj, arkit=True).rig.to_json()))
        self.assertIn("smile", plain)
        self.assertNotIn("mouthStretchRight", plain)
        self.assertTrue(plain < both)
        self.assertIn("mouthStretchRight", both)
        with tempfile.TemporaryDirectory() as tmp:
            rig_path = os.path.join(tmp, "rig.json")
            subprocess.run([helpers.FACERIG_CLI, "rig", self.obj, "-o", rig_path, "--presets", rig_checks.PRESETS,
                            "--presets", rig_checks.ARKIT], check=True, capture_output=True)
            with open(rig_path) as f:
                self.assertEqual(unfolded_for(json.load(f)), both)

    def test_user_data_is_not_touched_and_bad_arguments_are_refused(self):
        head = rig_checks.Head(self.obj)
        rest = head.rest.copy()
        head.rig.evaluate(head.rest, controls={"zygomatic_major": 1.0})
        self.assertTrue(np.array_equal(rest, head.rest))
        with self.assertRaises(ValueError):
            head.rig.evaluate(head.rest[:10])
        with self.assertRaises(ValueError):
            head.rig.evaluate(head.rest, controls={"not_a_muscle": 1.0})
        with self.assertRaises(ValueError):
            head.rig.evaluate(head.rest, contractions=np.zeros(3))


class SharedHeadsRigTest(unittest.TestCase):
    def path(self, rel):
        p = os.path.join(helpers.SHARED, "data", rel)
        if not os.path.isfile(p):
            self.skipTest("../shared not found: %s (real-head rig checks skipped)" % rel)
        return p

    def test_ict_neutral_is_symmetric_and_passes(self):
        check_head(self, self.path("ict_facekit/neutral.obj"), symmetric=True)

    def test_random_ict_identities_pass(self):
        # 7002, 7003 and 7008 line their eye sockets a little beyond the
        # eyeball, where the lids' rims once ran round behind the lids (blink
        # gaps of 1-14 % IOD). 7000 and 7002 folded 1-2 triangles below the
        # lower lid in disgust with a blink until the holds were evened out
        # for the expressions.
        for obj, _ in helpers.ict_heads((7000, 7002, 7003, 7008)):
            check_head(self, obj)

    def test_identities_that_broke_session_12s_rig_pass(self):
        # 7306: a smile raised one mouth corner 2.5 % IOD (zygomatic major
        # eased with risorius); 7408: a small hole by the right eye's outer
        # corner split its rims wrongly (open 4.7 % IOD); 7514: lips as far
        # forward as the nose, so the frame looked 22 degrees down; 7614:
        # the right eye stayed open 1.5 % IOD at the inner corner; 7503: its
        # right eye 1.22 % IOD where the meeting line bends round the caruncle.
        # 7514 also folded a triangle in viseme U (orbicularis oris with the
        # jaw at 4 degrees) until the muscles were unfolded with the jaw
        # turning their skin after them.
        for obj, _ in helpers.ict_heads((7306, 7408, 7503, 7514, 7614)):
            check_head(self, obj)

    def test_identities_that_broke_session_13s_rig_pass(self):
        # 7721: its right caruncle, along the upper rim, was taken for the
        # lower rim (open 5.3 % IOD); 7806: a sliver inside the mouth corner
        # turned over whenever the jaw opened; 7409: the upper lip's centre
        # rose 0.4 % IOD in disgust, at the edge of the levators' reach.
        for obj, _ in helpers.ict_heads((7409, 7721, 7806)):
            check_head(self, obj)

    def test_identities_that_broke_session_14s_rig_pass(self):
        # 7709: disgust turned a triangle under the nose over, the two
        # levators pulling it up from both sides (each muscle is now unfolded
        # with its mirror partner where their fields meet); 7810: easing
        # those once folded its left levator's pair by the nose wing.
        for obj, _ in helpers.ict_heads((7709, 7810)):
            check_head(self, obj)

    def test_identities_whose_mouth_slivers_folded_as_the_jaw_opened_pass(self):
        # 7216: two slivers on the lower lip, each with a short edge whose
        # ends' jaw weights differ by 0.01, turned over in every preset that
        # opens the jaw until the weights were evened out for up to 40
        # rounds (22 needed, 20 given). 7208: one inside the mouth corner
        # turned over at 4-5 degrees only (fear, visemes), which the jaw's
        # unfolding did not look at (8.3 degrees and up).
        for obj, _ in helpers.ict_heads((7208, 7216)):
            check_head(self, obj)

    def test_an_identity_whose_squint_folded_with_its_partial_blink_passes(self):
        # 7602's eyeSquintRight (orbicularis oculi with a fifth of a blink)
        # turned 2 triangles by the eye over that neither turns alone, until
        # the muscles were unfolded with the lids blinking after them.
        for obj, _ in helpers.ict_heads((7602,)):
            check_head(self, obj)

    def test_an_identity_whose_arkit_mouth_shapes_folded_passes(self):
        # 7423's mouthStretchRight (risorius with a little depressor anguli
        # oris) folded 1-3 triangles while the rig was built for the presets
        # alone; built for the ARKit shapes too, mouthFrownRight (the
        # depressor alone) folded 10, eased for the stretch and never tested
        # alone again. Each muscle alone is tested again once eased.
        for obj, _ in helpers.ict_heads((7423,)):
            check_head(self, obj)

    def test_identities_whose_inner_corners_folded_pass(self):
        # The closed lids' mend stopped short at the inner corner, held to a
        # closed eye, and 5 (7301) and 6 (7822) triangles stayed turned over;
        # it may open the eye a little now, and the rims meet again after.
        # 7320 folded one at the outer corner until the corners were closed
        # too where the closed lid still folds.
        for obj, _ in helpers.ict_heads((7301, 7320, 7822)):
            check_head(self, obj)

    def test_untextured_identities_pass_and_their_brows_and_lips_lie_near(self):
        # Without a texture the brows and the lips' centres are estimated.
        # Placed by offsets from the eye corners alone the brows lay 13-25 %
        # IOD off ICT's, 4-13 % too low and behind the brow ridge, and
        # snapped onto the upper lid's skin: a blink on top of surprise
        # folded 10043's lid (4 triangles) and 10065's (8). Carried out to
        # the skin above the corners they lie 4 % IOD off on average. The
        # lips' centres, offset from the mouth corners, lay 12 % off (behind
        # the lips) and the jaw was cut through the corners' middle; from the
        # midline's profile they lie 2 % off.
        brows = ("brow_inner_L", "brow_inner_R", "brow_outer_L", "brow_outer_R")
        lips = ("lip_upper_center", "lip_lower_center")
        for obj, ref in helpers.ict_heads((10043, 10065), texture=False):
            head = check_head(self, obj)
            with open(ref) as f:  # (the OBJ's own coordinates, as the rig's)
                reference = {k: np.asarray(v["xyz"], float) for k, v in json.load(f)["landmarks"].items() if v}
            iod = np.linalg.norm(np.subtract(reference["eye_outer_L"], reference["eye_outer_R"]))
            for names, tolerance in ((brows, 0.12), (lips, 0.08)):
                for name in names:
                    with self.subTest(head=head.name, landmark=name):
                        self.assertLess(np.linalg.norm(head.point(name) - reference[name]) / iod, tolerance)

    def test_noisy_identities_close_their_eyes(self):
        # Noise of a twentieth of an edge (3e-4 of the head's size) tipped
        # single triangles across the lines between lid, eyeball and socket
        # lining, and the rims ran round the holes: 7001 stayed open 2.7 %
        # IOD and 7008 4.0 % before the openings were found on a smoothed copy.
        for obj, _ in helpers.ict_heads((7001, 7008)):
            check_head(self, obj, jitter=3e-4, seed=1)

    def test_decimated_identities_pass(self):
        # Another, irregular triangulation: a third of the faces, large
        # triangles across the cheeks. The zygomatic major with the zygomatic
        # minor folded 1-2 of those in a smile before each expression's
        # muscles were unfolded together.
        for obj, _ in helpers.ict_heads((7000, 7004)):
            check_head(self, helpers.decimated(obj, 0.35))

    def test_coarser_decimated_identities_close_their_eyes(self):
        # A quarter and a seventh of the faces: 4-10 vertices a rim. One
        # rim's straight edges sagged inside the curve the other's vertices
        # meet on, or ran up to a blunt corner that stays: 7004's left eye
        # closed to 2.6 % IOD and 7009's to 2.6 % before the rim vertices
        # went onto the other rim's edges.
        for (obj, _), ratio in zip(helpers.ict_heads((7004, 7009)), (0.25, 0.15)):
            check_head(self, helpers.decimated(obj, ratio))

    def test_an_identity_whose_eye_was_found_as_one_point_is_rigged(self):
        # ICT 7006 at a seventh of its faces: both corners of the left eye
        # were found on one vertex, its orbicularis oculi had no width and
        # there was no rig at all. That eye's corners are now the right
        # eye's mirrored. Its upper lip's centre is found just past the
        # mouth's slit at this coarseness, and stayed in disgust until the
        # lip muscles' pull faded out past the slit instead of stopping there.
        (obj, _), = helpers.ict_heads((7006,))
        head = rig_checks.Head(helpers.decimated(obj, 0.143), arkit=True)
        self.assertTrue(any("mirrored from the right eye" in n for n in head.rig.notes), head.rig.notes)
        for r in rig_checks.run_checks(head, False, True, True):
            with self.subTest(check=r.check):
                self.assertTrue(r.passed, "%s: %s" % (r.check, r.detail))

    def test_makehuman_head_passes(self):
        # Another topology, coarse, no texture (its upper lip rose 0.2 % IOD in disgust).
        check_head(self, self.path("makehuman/makehuman_head.obj"))

    def test_scan_passes(self):
        check_head(self, self.path("lee_perry_smith/lee_perry_smith.obj"))

    def test_mediapipe_mask_passes(self):
        check_head(self, self.path("mediapipe_canonical/canonical_face_model.obj"))


if __name__ == "__main__":
    unittest.main()
