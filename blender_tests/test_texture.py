"""Texture landmarks (lips and brows from colour): through Blender's
materials, from vertex colours, without colour, on shared ICT heads with
painted textures, and with models trained by `facerig train-texture`."""
import json
import os
import subprocess
import tempfile
import unittest

import bpy
import numpy as np

import helpers
from facerig import api, native

SAMPLE_TOLERANCE = 0.15  # a regression tripwire on the project's own head
LIP_TOLERANCE = 0.08     # real heads (shared): measured 1-4 % today
BROW_TOLERANCE = 0.12    # measured 2-6 % today


class SampleHeadTextureTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()
        self.obj_path, self.ref_path = helpers.sample_head()
        self.head = helpers.import_obj(self.obj_path)
        self.ref = helpers.reference_points(self.ref_path)

    def check_texture_points(self, result, title):
        self.assertEqual(result["colour"], "texture")
        found = helpers.world_landmarks(result, self.head)
        errors = helpers.landmark_errors(found, self.ref, helpers.TEXTURE_NAMES)
        helpers.print_errors(title, errors)
        missing = {n: result["reasons"].get(n) for n, e in errors.items() if e is None}
        self.assertEqual(missing, {}, "texture landmarks not found")
        too_far = {n: "%.1f %%" % (100 * e) for n, e in errors.items() if e > SAMPLE_TOLERANCE}
        self.assertEqual(too_far, {})
        for n in helpers.TEXTURE_NAMES:
            self.assertTrue(0.0 < result["landmarks"][n]["confidence"] <= 1.0, n)

    def test_material_image_gives_the_texture_landmarks(self):
        self.check_texture_points(api.detect_landmarks(self.head), "sample head, colour from the material")

    def test_a_large_image_is_read_from_its_file_with_the_same_result(self):
        # Large images go to the core as their file (FROM_FILE_TEXELS); with
        # the limit at 0 the sample head's 1024 x 1024 PNG does: the same
        # 21 landmarks as from Blender's pixels, to rounding.
        from facerig import mesh_io
        from_pixels = api.detect_landmarks(self.head)
        limit = mesh_io.FROM_FILE_TEXELS
        mesh_io.FROM_FILE_TEXELS = 0
        try:
            _, images, _, notes = mesh_io.surface_colour(self.head)
            from_file = api.detect_landmarks(self.head)
        finally:
            mesh_io.FROM_FILE_TEXELS = limit
        self.assertTrue(any(isinstance(i, str) for i in images), images)
        self.assertEqual(notes, [])
        self.check_texture_points(from_file, "sample head, colour from the image file")
        for name, point in from_pixels["landmarks"].items():
            other = from_file["landmarks"][name]
            if point is None:
                self.assertIsNone(other, name)
                continue
            self.assertLess(np.linalg.norm(np.subtract(point["xyz"], other["xyz"])), 1e-6, name)

    def test_vertex_colours_stand_in_for_a_texture(self):
        # The colours the texture gave, as a colour attribute, with the image removed.
        module = native.get()
        vertices, triangles, uvs = api.mesh_io.mesh_arrays(self.head)
        materials, images, _, _ = api.mesh_io.surface_colour(self.head)
        seen = module.detect_landmarks(vertices, triangles, uvs=uvs, triangle_materials=materials, images=images,
                                       colours=True)
        attr = self.head.data.color_attributes.new("painted", 'FLOAT_COLOR', 'POINT')
        rgba = np.concatenate([seen["vertex_rgb"], np.ones((len(vertices), 1))], axis=1).astype(np.float32)
        attr.data.foreach_set("color_srgb", rgba.ravel())
        self.head.data.color_attributes.active_color = attr
        self.strip_images()
        result = api.detect_landmarks(self.head)
        self.assertEqual(result["colour"], "vertex colours")
        found = helpers.world_landmarks(result, self.head)
        errors = helpers.landmark_errors(found, self.ref, helpers.TEXTURE_NAMES)
        helpers.print_errors("sample head, colour attribute", errors)
        self.assertEqual({n: e for n, e in errors.items() if e is None or e > SAMPLE_TOLERANCE}, {})

    def strip_images(self):
        for slot in self.head.material_slots:
            if slot.material and slot.material.node_tree:
                for node in slot.material.node_tree.nodes:
                    if node.type == 'TEX_IMAGE':
                        node.image = None

    def test_a_grey_head_gives_no_texture_points_and_all_geometric_ones(self):
        self.strip_images()
        for result in (api.detect_landmarks(self.head), api.detect_landmarks(self.head, use_colour=False)):
            self.assertIsNone(result["colour"])
            for n in helpers.TEXTURE_NAMES:
                self.assertIsNone(result["landmarks"][n], n)
                self.assertTrue(result["reasons"][n], n)
            for n in helpers.GEOMETRIC_NAMES:
                self.assertIsNotNone(result["landmarks"][n], "%s: %s" % (n, result["reasons"].get(n)))


    def test_a_plain_or_random_image_finds_no_lips_or_brows(self):
        # Colour that says nothing (one flat grey, or pure noise) gives
        # reasons, not points made up from nothing.
        module = native.get()
        vertices, triangles, uvs = api.mesh_io.mesh_arrays(self.head)
        materials, images, _, _ = api.mesh_io.surface_colour(self.head)
        rng = np.random.default_rng(0)
        for fill in (np.full((4, 4, 3), 0.6, np.float32), rng.uniform(0, 1, (256, 256, 3)).astype(np.float32)):
            result = module.detect_landmarks(vertices, triangles, uvs=uvs, triangle_materials=materials,
                                             images=[fill for _ in images])
            self.assertEqual(result["colour"], "texture")
            for n in helpers.TEXTURE_NAMES:
                self.assertIsNone(result["landmarks"][n], n)
                self.assertIn("found", result["reasons"][n], n)


class SharedTexturedHeadsTest(unittest.TestCase):
    """ICT heads with painted textures (random skin, lip and brow colours)."""

    def test_ict_heads(self):
        module = native.get()
        worst = {}
        for obj, ref_path in helpers.ict_heads((9100, 9101, 9102)):
            m = module.read_obj(obj, load_images=True)
            result = module.detect_landmarks(m["vertices"], m["triangles"], uvs=m.get("corner_uvs"),
                                             triangle_materials=m["triangle_material"], images=m["images"])
            with open(ref_path) as f:
                ref = {k: np.asarray(v["xyz"]) for k, v in json.load(f)["landmarks"].items() if v}
            iod = np.linalg.norm(ref["eye_outer_L"] - ref["eye_outer_R"])
            for n in helpers.TEXTURE_NAMES:
                p = result["landmarks"][n]
                self.assertIsNotNone(p, "%s %s: %s" % (os.path.basename(obj), n, result["reasons"].get(n)))
                e = np.linalg.norm(np.asarray(p["xyz"]) - ref[n]) / iod
                worst[n] = max(worst.get(n, 0.0), e)
        helpers.print_errors("ICT textured heads, worst of 3", worst)
        too_far = {n: "%.1f %%" % (100 * e) for n, e in worst.items()
                   if e > (BROW_TOLERANCE if n.startswith("brow") else LIP_TOLERANCE)}
        self.assertEqual(too_far, {})


class TrainTextureTest(unittest.TestCase):
    def test_trained_models_are_written_and_used(self):
        if not os.access(helpers.FACERIG_CLI, os.X_OK):
            self.fail("the CLI %s is not built" % helpers.FACERIG_CLI)
        obj, ref = helpers.sample_head()
        out = tempfile.mkdtemp(prefix="facerig_train_")
        models = os.path.join(out, "models.json")
        run = subprocess.run([helpers.FACERIG_CLI, "train-texture", obj, helpers.sample_labels(), "-o", models],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        with open(models) as f:
            doc = json.load(f)
        self.assertEqual(doc["format"], "facerig-texture-models")
        # Lips are darker and redder than the skin they sit on, brows darker still.
        lips, brows = doc["lips"]["mean"], doc["brows"]["mean"]
        self.assertLess(lips[0], 1.0)
        self.assertGreater(lips[1], 0.0)
        self.assertLess(brows[0], lips[0])
        self.assertGreater(doc["lips"]["samples"], 20)
        pred = os.path.join(out, "pred.json")
        run = subprocess.run([helpers.FACERIG_CLI, "detect", obj, "-o", pred, "--texture-models", models],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        with open(pred) as f:
            result = json.load(f)
        for n in helpers.TEXTURE_NAMES:
            self.assertIsNotNone(result["landmarks"][n], "%s: %s" % (n, result["reasons"].get(n)))
        # The same models through the API, on the head imported into Blender.
        helpers.fresh_scene()
        head = helpers.import_obj(obj)
        result = api.detect_landmarks(head, texture_models=models)
        for n in helpers.TEXTURE_NAMES:
            self.assertIsNotNone(result["landmarks"][n], "%s: %s" % (n, result["reasons"].get(n)))
        with self.assertRaises(api.FaceRigError):
            api.detect_landmarks(head, texture_models=os.path.join(out, "missing.json"))
        with open(os.path.join(out, "broken.json"), "w") as f:
            f.write("{}")
        with self.assertRaises(api.FaceRigError):
            api.detect_landmarks(head, texture_models=os.path.join(out, "broken.json"))
        # A label file without enough samples is a clear error, not a crash.
        bad = os.path.join(out, "labels.json")
        with open(bad, "w") as f:
            json.dump({"lips": [0, 1], "brows": []}, f)
        run = subprocess.run([helpers.FACERIG_CLI, "train-texture", obj, bad, "-o", models],
                             capture_output=True, text=True)
        self.assertEqual(run.returncode, 1)
        self.assertIn("training needs at least", run.stderr)


if __name__ == "__main__":
    unittest.main()
