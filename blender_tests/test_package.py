"""The add-on zip (scripts/package_addon.sh) installs and enables in a clean
Blender; preferences and panel explain a missing native module instead of
raising; data files and rigging defaults are found."""
import os
import subprocess
import sys
import tempfile
import unittest
import zipfile
from unittest import mock

import bpy

import helpers
from facerig import data_files, errors, native, panels, preferences

PACKAGE_SCRIPT = os.path.join(helpers.ROOT, "scripts", "package_addon.sh")
ZIP_PATH = os.path.join(helpers.ROOT, "dist", "facerig.zip")
MARKER = "FACERIG_ZIP_INSTALL_OK"

# Runs in a separate Blender whose user folders are temporary: installs the
# zip the way Preferences > Add-ons > Install does, enables it, and checks
# that everything comes from the installed copy.
INSTALL_SCRIPT = r'''
import os, sys
import addon_utils, bpy

zip_path, user_dir, marker = sys.argv[sys.argv.index("--") + 1:]

def inside(path, folder):
    return os.path.realpath(path).startswith(os.path.realpath(folder) + os.sep)

def fail(exception):   # addon_utils only prints enable errors; make them fail the run
    raise exception

assert bpy.ops.preferences.addon_install(filepath=zip_path) == {"FINISHED"}
assert addon_utils.enable("facerig", default_set=True, handle_error=fail) is not None
import facerig.data_files   # register() does not import data_files
assert inside(bpy.utils.user_resource("CONFIG"), user_dir), "would write the real user config"
installed = os.path.dirname(facerig.__file__)
assert inside(installed, user_dir), "add-on loaded from " + installed
assert facerig.native.available(), facerig.native.diagnosis()
import facerig_native   # loaded by native.available() above, from the first folder that has it
assert inside(facerig_native.__file__, installed), "module loaded from " + facerig_native.__file__
presets = facerig.data_files.path("presets.json")
assert inside(presets, installed), "presets.json found at " + presets

prefs = bpy.context.preferences.addons["facerig"].preferences
prefs.blink_steps, prefs.use_colour = 6, False
values = facerig.preferences.defaults()
assert values["blink_steps"] == 6 and values["use_colour"] is False, values
print(marker, facerig_native.__file__)
'''

_packaged = None


def package():
    """Runs scripts/package_addon.sh once per test run; returns its output."""
    global _packaged
    if _packaged is None:
        proc = subprocess.run([PACKAGE_SCRIPT], cwd=helpers.ROOT, stdin=subprocess.DEVNULL,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if proc.returncode != 0:
            raise AssertionError("package_addon.sh failed (%d):\n%s" % (proc.returncode, proc.stdout))
        _packaged = proc.stdout
    return _packaged


def blender_env(user_dir):
    """The environment for a Blender that reads and writes only under user_dir,
    and finds the native module only where the installed add-on has it."""
    env = dict(os.environ)
    env.pop(native.ENV_VAR, None)
    for var in ("SCRIPTS", "CONFIG", "DATAFILES"):
        env["BLENDER_USER_" + var] = os.path.join(user_dir, var.lower())
    return env


class PackageTest(unittest.TestCase):
    def test_zip_members(self):
        output = package()
        self.assertIn(ZIP_PATH, output)
        with zipfile.ZipFile(ZIP_PATH) as z:
            names = z.namelist()
        self.assertEqual(names, sorted(names))   # deterministic order
        self.assertEqual({n.split("/")[0] for n in names}, {"facerig"})
        for name in ("facerig/__init__.py", "facerig/native.py", "facerig/data_files.py",
                     "facerig/preferences.py", "facerig/" + native.expected_filename(),
                     "facerig/data/presets.json", "facerig/data/arkit.json"):
            self.assertIn(name, names)
        self.assertFalse([n for n in names if "__pycache__" in n or n.endswith(".pyc")])

    def test_installs_and_enables_from_the_zip(self):
        package()
        with tempfile.TemporaryDirectory(prefix="facerig_user_") as user_dir:
            env = blender_env(user_dir)
            script = os.path.join(user_dir, "install_check.py")
            with open(script, "w") as f:
                f.write(INSTALL_SCRIPT)
            proc = subprocess.run(
                [bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1",
                 "--python", script, "--", ZIP_PATH, user_dir, MARKER],
                env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                text=True, timeout=120)
        self.assertEqual(proc.returncode, 0, proc.stdout)
        self.assertIn(MARKER, proc.stdout)


def draw(cls):
    """Calls cls.draw on a stand-in holding a recording layout and the default option values."""
    stand_in = type("DrawStandIn", (), dict(preferences.defaults()))()
    stand_in.layout = helpers.RecordingLayout()
    cls.draw(stand_in, bpy.context)
    return stand_in.layout


class MissingModuleTest(unittest.TestCase):
    def setUp(self):
        helpers.fresh_scene()

    def test_draws_explain_a_missing_module(self):
        with tempfile.TemporaryDirectory() as empty:
            module, text = native.find_and_load([("empty folder", empty)])
        self.assertIsNone(module)
        self.assertIn("Python %d.%d.%d" % sys.version_info[:3], text)
        self.assertIn(native.expected_filename(), text)
        # Patched on the module, so panels and preferences see it; restored on exit.
        with mock.patch.object(native, "available", lambda: False), \
                mock.patch.object(native, "diagnosis", lambda: text):
            layouts = [draw(preferences.FACERIG_AddonPreferences), draw(panels.FACERIG_PT_main)]
        for layout in layouts:
            self.assertTrue(any(native.expected_filename() in line for line in layout.labels), layout.labels)
            self.assertFalse(any("Traceback" in line for line in layout.labels))
        self.assertTrue(native.available())   # the real state is back for the other tests

    def test_preferences_show_the_loaded_module(self):
        layout = draw(preferences.FACERIG_AddonPreferences)
        module = native.get()
        self.assertTrue(any(module.__file__ in line and module.__version__ in line for line in layout.labels),
                        layout.labels)
        self.assertIn("Defaults for Auto-rig face", layout.labels)
        self.assertEqual(layout.props, [name for name, *_ in preferences.OPTIONS])


class DefaultsTest(unittest.TestCase):
    def test_declared_defaults_when_not_enabled(self):
        self.assertIsNone(bpy.context.preferences.addons.get(preferences.ADDON_NAME))
        self.assertEqual(preferences.defaults(), {
            "use_colour": True, "use_axis_hint": True, "arkit_shapes": True,
            "blink_steps": 8, "preset_actions": True, "pictures": True})

    def test_properties_match_the_table(self):
        helpers.fresh_scene()
        rna = preferences.FACERIG_AddonPreferences.bl_rna.properties
        for name, _, default, description, _ in preferences.OPTIONS:
            self.assertEqual(rna[name].default, default)
            self.assertEqual(rna[name].description, description)
        self.assertEqual((rna["blink_steps"].hard_min, rna["blink_steps"].hard_max), (1, 8))


class DataFilesTest(unittest.TestCase):
    def test_development_checkout_finds_native_data(self):
        for name in ("presets.json", "arkit.json"):
            path = data_files.path(name)
            self.assertTrue(os.path.isfile(path), path)
            self.assertTrue(data_files.read_text(name).lstrip().startswith("{"))

    def test_missing_file_says_where_it_looked(self):
        with self.assertRaises(errors.FaceRigError) as caught:
            data_files.path("no_such_file.json")
        message = str(caught.exception)
        self.assertIn("no_such_file.json", message)
        for _, folder in data_files.search_dirs():
            self.assertIn(folder, message)


if __name__ == "__main__":
    unittest.main()
