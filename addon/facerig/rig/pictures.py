"""Pictures of what the rig saw and built (the paper's figures 6 and 8):
curvature maps as colour attributes on the head, the muscles as a curve object.

Colour attributes are added without making them the active or render one,
so the user's vertex-colour setup looks as before.
"""
import bpy
import numpy as np

from . import record

CURVATURE, NORMAL_RATE = "FaceRig_curvature", "FaceRig_normal_change"


def _diverging(t):
    """t in [0, 1] -> blue (0), white (0.5), red (1), as (N, 4) RGBA."""
    t = np.clip(t, 0.0, 1.0)[:, None]
    blue, white, red = np.array([0.1, 0.25, 0.9]), np.ones(3), np.array([0.9, 0.15, 0.1])
    rgb = np.where(t < 0.5, blue + (white - blue) * (t * 2), white + (red - white) * (t * 2 - 1))
    return np.hstack([rgb, np.ones((len(t), 1))])


def _sequential(t):
    """t in [0, 1] -> dark blue .. yellow, as (N, 4) RGBA."""
    t = np.clip(t, 0.0, 1.0)[:, None]
    low, high = np.array([0.05, 0.05, 0.3]), np.array([1.0, 0.9, 0.1])
    return np.hstack([low + (high - low) * t, np.ones((len(t), 1))])


def _linear(rgba):
    """The maps are picked as display (sRGB) colours; a float colour attribute holds linear ones."""
    rgb = rgba[:, :3]
    rgb = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    return np.hstack([rgb, rgba[:, 3:]])


def _rank(x):
    """Each value's rank in [0, 1]: a few extreme values at creases would
    otherwise wash out the rest of the picture."""
    rank = np.empty(len(x))
    rank[np.argsort(x, kind="stable")] = np.arange(len(x)) / max(len(x) - 1, 1)
    return rank


def _signed_rank(k):
    """0.5 where the curvature is 0, towards 1 (elliptic: tips, bumps) and 0
    (saddles: the groove around a nostril, the lip line) by the rank of |k|."""
    return 0.5 + 0.5 * np.sign(k) * _rank(np.abs(k))


def colour_attributes(head, fields):
    """Adds the curvature pictures from surface_fields; returns their names."""
    attributes = head.data.color_attributes
    active, render = attributes.active_color_index, attributes.render_color_index
    had_any = len(attributes) > 0
    names = []
    for name, rgba in ((CURVATURE, _diverging(_signed_rank(np.asarray(fields["gaussian"])))),
                       (NORMAL_RATE, _sequential(_rank(np.asarray(fields["normal_rate"]))))):
        attribute = attributes.new(name, 'FLOAT_COLOR', 'POINT')
        attribute.data.foreach_set("color", _linear(rgba).astype(np.float32).ravel())
        names.append(attribute.name)
    if had_any:
        attributes.active_color_index, attributes.render_color_index = active, render
    return names


def remove_colour_attributes(head, names):
    attributes = head.data.color_attributes
    for name in names:
        attribute = attributes.get(name)
        if attribute is not None:
            attributes.remove(attribute)


def _ellipse(m, count=32):
    a = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)[:, None]
    return (np.asarray(m["centre"]) + np.cos(a) * m["lx"] * np.asarray(m["axis_x"])
            + np.sin(a) * m["ly"] * np.asarray(m["axis_y"]))


def muscle_curves(head, collection, muscles, name, thickness):
    """A curve object with one spline per muscle: linear ones from origin to
    insertion, sphincters as their ellipse."""
    curve = bpy.data.curves.new(name, 'CURVE')
    curve.dimensions = '3D'
    curve.bevel_depth = thickness
    for m in muscles:
        points = _ellipse(m) if m["type"] == "sphincter" else np.array([m["origin"], m["insertion"]])
        spline = curve.splines.new('POLY')
        spline.points.add(len(points) - 1)
        spline.points.foreach_set("co", np.hstack([points, np.ones((len(points), 1))]).astype(np.float32).ravel())
        spline.use_cyclic_u = m["type"] == "sphincter"
    obj = bpy.data.objects.new(name, curve)
    collection.objects.link(obj)
    obj.parent = head
    obj.hide_render = True
    obj.show_in_front = True   # the muscles lie under the skin they move
    record.tag(obj, head, "muscles")
    return obj
