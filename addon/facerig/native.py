"""Importing the compiled core (facerig_native), and the diagnosis when it fails.

The module is looked for, in order:
  1. the add-on's own folder (a bundled .so in an installed add-on),
  2. the folder named by the environment variable FACERIG_NATIVE_DIR,
  3. the repository's build/python, next to the add-on source (development).
Only a file built for the running Python (its exact extension suffix, e.g.
facerig_native.cpython-311-x86_64-linux-gnu.so) is tried. When none loads,
`diagnosis()` says why in a few lines (no traceback), and `get()` raises
FaceRigError with that text.
"""
import importlib.machinery
import importlib.util
import os
import sys
import sysconfig

from .errors import FaceRigError

MODULE_NAME = "facerig_native"
ENV_VAR = "FACERIG_NATIVE_DIR"

_ADDON_DIR = os.path.dirname(os.path.realpath(__file__))   # a symlinked add-on finds the repository
_module = None
_diagnosis = None


def expected_filename():
    """The module's file name for the running Python."""
    return MODULE_NAME + (sysconfig.get_config_var("EXT_SUFFIX") or ".so")


def search_dirs():
    """[(label, folder)] in search order (folders may not exist)."""
    dirs = [("add-on folder", _ADDON_DIR)]
    env = os.environ.get(ENV_VAR)
    if env:
        dirs.append((ENV_VAR, os.path.abspath(env)))
    dirs.append(("repository build", os.path.normpath(os.path.join(_ADDON_DIR, "..", "..", "build", "python"))))
    return dirs


def _python_version():
    return "%d.%d.%d" % sys.version_info[:3]


def _load_from(path):
    """Import the extension module at path under its own name."""
    loader = importlib.machinery.ExtensionFileLoader(MODULE_NAME, path)
    spec = importlib.util.spec_from_file_location(MODULE_NAME, path, loader=loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    sys.modules[MODULE_NAME] = module
    return module


def find_and_load(dirs):
    """Tries each (label, folder); returns (module or None, diagnosis or None)."""
    wanted = expected_filename()
    notes = []
    for label, folder in dirs:
        path = os.path.join(folder, wanted)
        if os.path.isfile(path):
            try:
                return _load_from(path), None
            except Exception as e:  # a broken or incompatible file: say so, try the next folder
                first_line = (str(e).strip().splitlines() or [type(e).__name__])[0]
                notes.append("  %s: %s could not be loaded: %s" % (label, path, first_line))
                continue
        others = []
        if os.path.isdir(folder):
            others = sorted(f for f in os.listdir(folder)
                            if f.startswith(MODULE_NAME + ".") and f.endswith((".so", ".pyd")))
        if others:
            notes.append("  %s: %s has %s, built for another Python" % (label, folder, ", ".join(others)))
        else:
            notes.append("  %s: %s (not there)" % (label, folder))
    text = ("The Face Rig native module is not available.\n"
            "Blender runs Python %s; it needs the file %s.\n"
            "Folders searched:\n%s\n"
            "Build it with ./scripts/build.sh in the repository, or set %s to the folder that holds it."
            % (_python_version(), wanted, "\n".join(notes), ENV_VAR))
    return None, text


def load():
    """The module, or None (then see diagnosis()). Loads once."""
    global _module, _diagnosis
    if _module is None:
        cached = sys.modules.get(MODULE_NAME)
        if cached is not None:
            _module, _diagnosis = cached, None
        else:
            _module, _diagnosis = find_and_load(search_dirs())
    return _module


def available():
    return load() is not None


def diagnosis():
    """Why the module is unavailable (a few lines for users), or None when it loaded."""
    load()
    return _diagnosis


def get():
    """The module; raises FaceRigError with the diagnosis when it cannot be loaded."""
    module = load()
    if module is None:
        raise FaceRigError(_diagnosis)
    return module
