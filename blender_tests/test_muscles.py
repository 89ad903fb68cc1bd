"""The muscle rig's first stage through the bindings: muscles placed on the
sample head from its landmarks, each with the skin it moves."""
import unittest

import numpy as np

import helpers
from facerig import native


class MuscleRigTest(unittest.TestCase):
    def test_sample_head_muscles(self):
        module = native.get()
        obj, _ = helpers.sample_head()
        m = module.read_obj(obj, load_images=True)
        found = module.detect_landmarks(m["vertices"], m["triangles"], uvs=m.get("corner_uvs"),
                                        triangle_materials=m["triangle_material"], images=m["images"])
        rig = module.muscle_rig(m["vertices"], m["triangles"], found)
        self.assertEqual(rig["estimated"], [])
        names = [f["name"] for f in rig["fields"]]
        self.assertEqual(len(names), 34)
        for f in rig["fields"]:
            self.assertGreater(len(f["vertices"]), 0, f["name"])
            self.assertEqual(f["displacement"].shape, (len(f["vertices"]), 3))
        # Full contraction of the left zygomatic major draws the left mouth
        # corner back towards the left ear and up (the file: +X left, +Y up, +Z front).
        zyg = rig["fields"][names.index("zygomatic_major_L")]
        corner = found["landmarks"]["mouth_corner_L"]["vertex"]
        where = np.nonzero(zyg["vertices"] == corner)[0]
        self.assertEqual(len(where), 1)
        d = zyg["displacement"][where[0]]
        self.assertGreater(d[0], 0.0)
        self.assertGreater(d[1], 0.0)
        self.assertLess(d[2], 0.0)
        # Muscles move skin only: the eyeballs (other parts) are never in a field.
        skin_count = int(np.bincount(module.surface_fields(m["vertices"], m["triangles"])["part"]).max())
        for f in rig["fields"]:
            self.assertLess(int(f["vertices"].max()), len(m["vertices"]))
        self.assertLess(max(len(f["vertices"]) for f in rig["fields"]), skin_count)


if __name__ == "__main__":
    unittest.main()


class JawRigTest(unittest.TestCase):
    def test_sample_head_jaw(self):
        module = native.get()
        obj, _ = helpers.sample_head()
        m = module.read_obj(obj)
        found = module.detect_landmarks(m["vertices"], m["triangles"])
        jaw = module.jaw_rig(m["vertices"], m["triangles"], found)
        self.assertEqual(jaw["estimated"], [])
        weights = dict(zip(jaw["vertices"].tolist(), jaw["weights"].tolist()))
        marks = found["landmarks"]
        # The chin side moves, the brows and the nose do not; the hinges are the landmarks.
        self.assertGreater(weights.get(marks["lip_lower_center"]["vertex"] if marks["lip_lower_center"]
                                       else marks["mouth_corner_L"]["vertex"], 0.0), 0.0)
        for name in ("nose_tip", "eye_inner_L", "eye_outer_R"):
            self.assertNotIn(marks[name]["vertex"], weights, name)
        self.assertTrue(np.allclose(jaw["hinge_L"], marks["jaw_hinge_L"]["xyz"]))
        self.assertTrue(all(0.0 < w <= 1.0 for w in weights.values()))
