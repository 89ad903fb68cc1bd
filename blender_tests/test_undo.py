"""Undo and redo of Auto-rig face, Rebuild rig and Remove rig.

Runs blender_tests/undo_session.py in a windowed Blender on a virtual display
(xvfb-run, installed by scripts/setup.sh), because background Blender keeps
no undo steps.
"""
import os
import shutil
import subprocess
import unittest

import bpy

import helpers


class UndoTest(unittest.TestCase):
    def test_undo_and_redo_restore_the_head_exactly(self):
        xvfb = shutil.which("xvfb-run")
        self.assertIsNotNone(xvfb, "xvfb-run is missing: scripts/setup.sh installs it (package xvfb)")
        helpers.sample_head()   # generated here, so the session's own call finds it (and a failure shows here)
        env = dict(os.environ, FACERIG_SAMPLE_DIR=os.path.dirname(helpers.sample_head()[0]))
        proc = subprocess.run([xvfb, "-a", "-s", "-screen 0 1024x768x24", bpy.app.binary_path, "--factory-startup",
                               "--python", os.path.join(helpers.HERE, "undo_session.py")],
                              env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, timeout=300)
        self.assertIn("undo session: OK", proc.stdout, proc.stdout[-4000:])
        self.assertEqual(proc.returncode, 0, proc.stdout[-4000:])
