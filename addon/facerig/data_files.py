"""Finding the add-on's JSON data files (presets.json, arkit.json).

The repository keeps one copy in native/data/, shared with the C++ core and
its tests; scripts/package_addon.sh copies them into the zip's facerig/data/
because an installed add-on has no repository next to it. So the add-on's own
data/ folder is tried first, then the development checkout's native/data/.
"""
import os

from .errors import FaceRigError

_ADDON_DIR = os.path.dirname(os.path.realpath(__file__))   # a symlinked add-on finds the repository


def search_dirs():
    """[(label, folder)] in search order (folders may not exist)."""
    return [("add-on data folder", os.path.join(_ADDON_DIR, "data")),
            ("repository data", os.path.normpath(os.path.join(_ADDON_DIR, "..", "..", "native", "data")))]


def path(name):
    """The path of the data file `name`; FaceRigError says where it looked when absent."""
    dirs = search_dirs()
    for _, folder in dirs:
        candidate = os.path.join(folder, name)
        if os.path.isfile(candidate):
            return candidate
    raise FaceRigError("The Face Rig data file %s was not found. Looked in:\n%s\n"
                       "Reinstall the add-on from the zip made by scripts/package_addon.sh."
                       % (name, "\n".join("  %s: %s" % d for d in dirs)))


def read_text(name):
    with open(path(name), encoding="utf-8") as f:
        return f.read()


def rig_tables(presets_text, arkit_shapes):
    """The expression tables the muscles are made to pose without folds:
    the presets, and arkit.json's shapes when the rig keys them (unfolded
    for the presets alone, ICT 7423's mouthStretchRight folded 1-3
    triangles, and 2 decimated heads' smile or frown 1)."""
    return [presets_text] + ([read_text("arkit.json")] if arkit_shapes else [])
