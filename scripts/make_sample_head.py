#!/usr/bin/env python3
"""Generate the project's own sample head (a test fixture and demo input).

Usage: make_sample_head.py OUT_DIR [--seed N]      (numpy and the standard library)

Writes into OUT_DIR:
  sample_head.obj             "skin" (one connected quad mesh) and the separate
                              UV spheres "eyeball_L", "eyeball_R"; v/vt faces
  sample_head.mtl             skin material with map_Kd, plain Kd eye materials
  sample_head_color.png       1024x1024 skin texture, lips and brows painted
  sample_head_labels.png      where lips (red) and brows (green) were painted:
                              a training example for `facerig train-texture`
  sample_head.landmarks.json  the 21 reference landmarks, known by construction

Coordinates: centimetres, +Y up, the face looks +Z, the subject's own left is
+X (a head facing you has its L side on your right).  The origin is the head
centre: on the midline about 1 cm below the eyes and 1 cm above and in front
of the ear roots.  The nose tip lies about 11 cm in front of it, the crown
about 12 cm above it, the chin about 11 cm below.

Construction
------------
The skin is a star-shaped surface seen from RAY_ORIGIN inside the head: each
grid sample is a direction, and the skin point is where that ray leaves the
head.  The surface is therefore an embedding with outward normals by
construction, and most features are plain radial displacements:

1. Base: the exit radius of a smooth union of solids (cranium, cheeks, dental
   arch, tilted and tapered mandible, neck).  Its frontal projection (x, y)
   is the "face chart" in which the facial features are laid out, its side
   projection (z, y) the chart of the ears.
2. Relief: smooth bumps and creases in the face chart: brow ridge, orbits,
   cheekbones, temples, a nose (bridge, tip, alae ringed by the alar crease),
   philtrum, upper and lower lips meeting in a sharp mouth line that ends in
   corner dimples, labiomental fold, chin.
3. Eyelids: the skin is pushed out onto a shell just outside each eyeball,
   which forms the lid bulges and the upper lid crease.
4. Eye openings: inside each almond-shaped fissure the skin rolls over the lid
   margin and ends just outside the eyeball; the rest of the fissure is cut
   out, so the skin is one manifold surface whose only boundaries are the
   neck cut and the two eye holes, with the eyeball showing through.
5. Ears: a flap displaced out from the side of the head (about 2 cm) and
   leaning away from its front attachment, so the helix rim overhangs the
   scalp; concha, canal, tragus, antihelix and an attached lobe.
6. Sampling: a longitude/latitude grid whose spacing follows target edge
   lengths (about 2.5-3 mm on the face, finer across the eyes and lips),
   warped radially round each fissure and ear so samples gather on the lid
   margins and the ear rim.  UVs are the grid indices, and the texture is
   painted from the same chart coordinates as the relief, so the red lips
   cover exactly the lip bulges and the brows sit on the brow ridge.

Landmarks are skin points at chart positions fixed by the construction: the
fissure ends, the ends of the mouth line, the lip borders on the midline, the
brow stroke ends, the lateral edge of the ala, the skin in front of the
tragus, the lowest lobe-cheek junction, and the most anterior nose point
(found by a dense local search).  The seed varies the proportions by a few
percent (0 is as seeded as any other); the landmarks follow.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import random
import struct
import zlib

import numpy as np

RAY_ORIGIN = np.array([0.0, -2.0, -3.0])
NECK_BOTTOM_Y = -15.5
TEXTURE_SIZE = 1024
UP = np.array([0.0, 1.0, 0.0])


# --------------------------------------------------------------------------
# small maths


def smoothstep(edge0, edge1, x):
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def smax(a, b, k):
    """Cubic smooth maximum: a union whose seam is rounded over k, with
    continuous curvature so the seam leaves no shading line."""
    h = np.maximum(k - np.abs(a - b), 0.0) / k
    return np.maximum(a, b) + h * h * h * k / 6.0


def bump(r2):
    """Compact C2 bump of a squared normalised radius: 1 at 0, 0 from 1 on."""
    t = np.clip(1.0 - r2, 0.0, None)
    return t * t * t


def ellipse_r2(x, y, cx, cy, rx, ry):
    return ((x - cx) / rx) ** 2 + ((y - cy) / ry) ** 2


def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def directions(phi, theta):
    """Unit vectors; theta from +Y, phi from +Z towards +X (subject's left)."""
    st = np.sin(theta)
    return np.stack([st * np.sin(phi), np.cos(theta), st * np.cos(phi)], -1)


def angles(d):
    return np.arctan2(d[..., 0], d[..., 2]), np.arccos(np.clip(d[..., 1], -1.0, 1.0))


# --------------------------------------------------------------------------
# design: nominal shapes, varied per seed


@dataclasses.dataclass(frozen=True)
class Variation:
    """Seeded proportion factors (1 = nominal design)."""

    width: float = 1.0
    height: float = 1.0
    depth: float = 1.0
    eye_spacing: float = 1.0
    nose_projection: float = 1.0
    nose_width: float = 1.0
    mouth_width: float = 1.0
    lip_fullness: float = 1.0
    ear_size: float = 1.0
    jaw_width: float = 1.0
    brow_lift: float = 0.0


def variation_for_seed(seed):
    rng = random.Random(seed)

    def factor(percent):
        return 1.0 + rng.uniform(-percent, percent) / 100.0

    return Variation(
        width=factor(3), height=factor(2), depth=factor(2),
        eye_spacing=factor(3), nose_projection=factor(6), nose_width=factor(6),
        mouth_width=factor(4), lip_fullness=factor(10), ear_size=factor(4),
        jaw_width=factor(4), brow_lift=rng.uniform(-0.12, 0.12))


@dataclasses.dataclass(frozen=True)
class Ellipsoid:
    centre: tuple
    axes: tuple
    tilt: float = 0.0   # radians; positive turns the front (+z) end down
    taper: float = 0.0  # relative change of the x axis from back to front
    squareness: float = 2.0  # exponent of the frontal (x, y) section

    def field(self, p):
        q = p - np.asarray(self.centre)
        c, s = math.cos(self.tilt), math.sin(self.tilt)
        y = c * q[..., 1] + s * q[..., 2]
        z = -s * q[..., 1] + c * q[..., 2]
        x = q[..., 0] / (1.0 + self.taper * z / self.axes[2])
        n = self.squareness
        frontal = (np.abs(x / self.axes[0]) ** n + np.abs(y / self.axes[1]) ** n) ** (2.0 / n)
        return frontal + (z / self.axes[2]) ** 2 - 1.0


@dataclasses.dataclass(frozen=True)
class Neck:
    centre_z: float
    axes: tuple        # (x, z) half widths
    top_y: float       # hidden inside the cranium
    lean: float        # forward shift of the axis per cm of height

    def field(self, p):
        zc = self.centre_z + self.lean * (p[..., 1] + 8.0)
        tube = (p[..., 0] / self.axes[0]) ** 2 + ((p[..., 2] - zc) / self.axes[1]) ** 2 - 1.0
        return np.maximum(tube, p[..., 1] - self.top_y)


@dataclasses.dataclass(frozen=True)
class EyeShape:
    centre: tuple = (3.08, 1.15, 6.1)   # left eyeball centre
    radius: float = 1.22
    lid_thickness: float = 0.2
    rim_gap: float = 0.03               # eye hole rim outside the globe
    inner: tuple = (1.85, 1.12)         # fissure corners, face chart
    outer: tuple = (4.42, 1.24)
    upper: float = 0.6                  # lid arcs above / below the chord
    lower: float = 0.40


@dataclasses.dataclass(frozen=True)
class NoseShape:
    nasion_y: float = 1.8
    tip_y: float = -2.05
    nasion_h: float = 0.12
    tip_h: float = 1.65
    bridge_w: float = 1.1
    tip_w: float = 1.3
    tip_r: tuple = (0.9, 0.95, 1.15)    # x, above, below the tip
    ala: tuple = (1.15, -2.55)
    ala_r: tuple = (0.72, 0.56)
    ala_h: float = 0.68
    crease_depth: float = 0.16


@dataclasses.dataclass(frozen=True)
class MouthShape:
    y: float = -5.55                    # mouth line at the midline
    corner_x: float = 2.35
    corner_drop: float = 0.17
    upper_h: float = 0.85               # red lip heights at the midline
    lower_h: float = 0.88
    upper_full: float = 0.5
    lower_full: float = 0.5
    crease_depth: float = 0.22


@dataclasses.dataclass(frozen=True)
class BrowShape:
    inner: tuple = (1.1, 3.25)          # stroke centreline ends, face chart
    peak: tuple = (3.9, 3.78)
    outer: tuple = (5.75, 3.0)
    inner_width: float = 0.55
    outer_width: float = 0.12
    ridge_y: float = 2.75


@dataclasses.dataclass(frozen=True)
class EarShape:
    pivot: tuple = (-1.05, -1.1)        # (z, y) side chart: attachment centre
    tilt: float = 0.26                  # the ear's long axis leans back
    centre: tuple = (1.45, 0.3)         # outline centre, ear coords (back, up)
    half_width: float = 1.75
    half_width_lobe: float = 1.3
    half_height: float = 3.15
    protrusion: float = 2.0
    lean: float = 0.4                   # sideways lean per cm of protrusion


@dataclasses.dataclass(frozen=True)
class Head:
    skull: tuple
    blends: tuple
    eye: EyeShape
    nose: NoseShape
    mouth: MouthShape
    brow: BrowShape
    ear: EarShape
    scale: tuple


def build_head(v: Variation) -> Head:
    skull = (
        Ellipsoid((0.0, 3.6, -1.3), (7.5, 8.7, 9.7), taper=-0.03, squareness=2.35),  # cranium
        Ellipsoid((0.0, -1.5, 1.0), (7.3, 6.3, 8.2)),                        # cheeks, maxilla
        Ellipsoid((0.0, -5.0, 0.8), (6.0, 3.9, 8.3)),                        # dental arch
        Ellipsoid((0.0, -6.0, 0.2), (5.6 * v.jaw_width, 4.0, 8.3), tilt=0.33, taper=-0.35),  # mandible
        Neck(centre_z=-2.8, axes=(4.9, 5.1), top_y=1.0, lean=0.15),
    )
    blends = (None, 1.3, 2.0, 1.1, 0.9)     # rounding of each solid's seam with the ones before
    e = EyeShape()
    s = v.eye_spacing
    eye = dataclasses.replace(
        e, centre=(e.centre[0] * s,) + e.centre[1:],
        inner=(e.inner[0] * s, e.inner[1]), outer=(e.outer[0] * s, e.outer[1]))
    n = NoseShape()
    nose = dataclasses.replace(
        n, tip_h=n.tip_h * v.nose_projection, ala_h=n.ala_h * v.nose_projection,
        bridge_w=n.bridge_w * v.nose_width, tip_w=n.tip_w * v.nose_width,
        ala=(n.ala[0] * v.nose_width, n.ala[1]))
    m = MouthShape()
    mouth = dataclasses.replace(
        m, corner_x=m.corner_x * v.mouth_width, upper_h=m.upper_h * v.lip_fullness,
        lower_h=m.lower_h * v.lip_fullness, upper_full=m.upper_full * v.lip_fullness,
        lower_full=m.lower_full * v.lip_fullness)
    b = BrowShape()
    lift = np.array([0.0, v.brow_lift])
    brow = dataclasses.replace(
        b, inner=tuple(np.array(b.inner) + lift), peak=tuple(np.array(b.peak) + lift),
        outer=tuple(np.array(b.outer) + lift))
    a = EarShape()
    ear = dataclasses.replace(
        a, half_width=a.half_width * v.ear_size, half_height=a.half_height * v.ear_size,
        half_width_lobe=a.half_width_lobe * v.ear_size, protrusion=a.protrusion * v.ear_size)
    return Head(skull, blends, eye, nose, mouth, brow, ear, (v.width, v.height, v.depth))


# --------------------------------------------------------------------------
# base surface and charts


def exit_radius(field, dirs, r_max=40.0, iterations=16):
    """Distance from RAY_ORIGIN to where each ray leaves a star-shaped solid:
    bisection, then one secant step on the final bracket."""
    lo = np.zeros(dirs.shape[:-1])
    hi = np.full(dirs.shape[:-1], r_max)
    f_lo = field(RAY_ORIGIN + lo[..., None] * dirs)
    f_hi = field(RAY_ORIGIN + hi[..., None] * dirs)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        f_mid = field(RAY_ORIGIN + mid[..., None] * dirs)
        inside = f_mid < 0.0
        lo, f_lo = np.where(inside, mid, lo), np.where(inside, f_mid, f_lo)
        hi, f_hi = np.where(inside, hi, mid), np.where(inside, f_hi, f_mid)
    return lo + (hi - lo) * f_lo / np.minimum(f_lo - f_hi, -1e-12)


def check_star_shaped(head):
    """Every solid must contain RAY_ORIGIN, or its exit radius is undefined."""
    for solid in head.skull:
        if solid.field(RAY_ORIGIN[None, :])[0] >= 0.0:
            raise ValueError("RAY_ORIGIN lies outside %r" % (solid,))


def base_radius(dirs, head):
    radius = None
    for solid, blend in zip(head.skull, head.blends):
        r = exit_radius(solid.field, dirs)
        radius = r if radius is None else smax(radius, r, blend)
    return radius


def base_point(dirs, head):
    return RAY_ORIGIN + base_radius(dirs, head)[..., None] * dirs


def side_chart(p):
    return p[..., [2, 1]]


@dataclasses.dataclass(frozen=True)
class ChartPoints:
    """Points in a chart of the base surface: "front" is its (x, y), "side"
    its (z, y) on the given side (+1 the subject's left, -1 the right)."""

    chart: str
    points: object      # (n, 2) array-like
    side: int = 1

    def targets(self):
        return np.asarray(self.points, float).reshape(-1, 2)

    def guesses(self):
        t = self.targets()
        if self.chart == "front":
            return np.stack([t[:, 0], t[:, 1], np.full(len(t), 8.0)], 1)
        return np.stack([np.full(len(t), 7.0 * self.side), t[:, 1], t[:, 0]], 1)


def solve_charts(requests, head, iterations=7):
    """Directions whose base points sit at the requested chart positions: one
    batched Newton solve over (phi, theta) for every request."""
    names = list(requests)
    targets = np.concatenate([requests[k].targets() for k in names])
    front = np.concatenate([np.full(len(requests[k].targets()), requests[k].chart == "front") for k in names])
    guesses = np.concatenate([requests[k].guesses() for k in names])

    def chart(phi, theta):
        p = base_point(directions(phi, theta), head)
        return np.where(front[:, None], p[:, [0, 1]], p[:, [2, 1]])

    phi, theta = angles(normalize(guesses - RAY_ORIGIN))
    eps = 1e-5
    for _ in range(iterations):
        f0 = chart(phi, theta)
        jac = np.stack([(chart(phi + eps, theta) - f0) / eps, (chart(phi, theta + eps) - f0) / eps], -1)
        step = np.linalg.solve(jac, (targets - f0)[..., None])[..., 0]
        phi, theta = phi + step[:, 0], theta + step[:, 1]
    dirs = directions(phi, theta)
    ends = np.cumsum([len(requests[k].targets()) for k in names])
    return {k: dirs[e - len(requests[k].targets()):e] for k, e in zip(names, ends)}


# --------------------------------------------------------------------------
# facial relief (radial displacement in cm, laid out in the face chart)


def brow_ridge(x, y, head):
    arch = head.brow.ridge_y + 0.2 * np.exp(-((np.abs(x) - 2.8) / 1.6) ** 2)
    return 0.38 * np.exp(-((y - arch) / 0.65) ** 2) * bump((x / 5.8) ** 2)


def eye_sockets(x, y, head):
    """Orbits deep enough for the lid shells to form the lids; deepest at the
    nose side, where the inner canthus sits well behind the bridge."""
    cx, cy = head.eye.centre[0] - 0.15, 1.05
    ax = np.abs(x)
    ry = np.where(y > cy, 1.35, 1.6)
    r = np.sqrt(((ax - cx) / 2.15) ** 2 + ((y - cy) / ry) ** 2)
    depth = np.clip(1.2 - 0.45 * (ax - cx), 0.6, 1.9)
    return -depth * (1.0 - smoothstep(0.3, 1.0, r))


def cheekbones(x, y, head):
    return 0.45 * bump(ellipse_r2(np.abs(x), y, 4.6, -0.9, 2.1, 1.5))


def temples(x, y, head):
    return -0.35 * bump(ellipse_r2(np.abs(x), y, 6.4, 3.0, 1.3, 2.2))


def chin(x, y, head):
    mound = 0.42 * bump(ellipse_r2(x, y, 0.0, -8.85, 2.3, 1.6))
    fold = -0.22 * np.exp(-((y + 7.55) / 0.4) ** 2) * bump((x / 2.6) ** 2)
    return mound + fold


def nose_dorsum(x, y, n):
    t = np.clip((n.nasion_y - y) / (n.nasion_y - n.tip_y), 0.0, 1.0)
    height = n.nasion_h + (n.tip_h - n.nasion_h) * t ** 1.6
    width = n.bridge_w + (n.tip_w - n.bridge_w) * t ** 2
    along = smoothstep(n.nasion_y + 0.8, n.nasion_y - 0.2, y) * (1.0 - smoothstep(n.tip_y, n.tip_y - 0.9, y))
    return height * bump((x / width) ** 2) * along


def nose_tip(x, y, n):
    rx, r_up, r_down = n.tip_r
    ry = np.where(y > n.tip_y, r_up, r_down)
    return n.tip_h * bump(ellipse_r2(x, y, 0.0, n.tip_y, rx, ry)) ** 0.45


def ala_r2(x, y, n):
    return ellipse_r2(np.abs(x), y, n.ala[0], n.ala[1], n.ala_r[0], n.ala_r[1])


def nose(x, y, head):
    n = head.nose
    r2 = ala_r2(x, y, n)
    shape = smax(nose_dorsum(x, y, n), nose_tip(x, y, n), 0.35)
    wing = n.ala_h * np.clip(1.0 - r2, 0.0, None) ** 0.8
    shape = smax(shape, wing, 0.4)
    # the alar crease runs round the top and back of the wing, not under it;
    # it is a few grid spacings wide so that it is resolved
    r = np.sqrt(r2)
    crease = np.exp(-((r - 1.0) / 0.2) ** 2) * smoothstep(n.ala[1] - 0.7, n.ala[1], y)
    return shape - n.crease_depth * crease


def philtrum(x, y, head):
    band = smoothstep(-3.2, -3.6, y) * smoothstep(head.mouth.y + head.mouth.upper_h + 0.05,
                                                  head.mouth.y + head.mouth.upper_h + 0.35, y)
    groove = -0.07 * np.exp(-(x / 0.22) ** 2)
    columns = 0.05 * np.exp(-((np.abs(x) - 0.45) / 0.18) ** 2)
    return band * (groove + columns)


def mouth_line_y(x, m):
    return m.y - m.corner_drop * (x / m.corner_x) ** 2


def lip_heights(x, m):
    """Heights of the red upper and lower lip above / below the mouth line."""
    t2 = np.clip((x / m.corner_x) ** 2, 0.0, 1.0)
    bow = 0.08 * np.exp(-((np.abs(x) - 0.42) / 0.2) ** 2) - 0.03 * np.exp(-(x / 0.15) ** 2)
    upper = m.upper_h * (1.0 - t2) ** 0.6 + bow * (1.0 - t2)
    lower = m.lower_h * (1.0 - t2) ** 0.5
    return upper, lower


def lips(x, y, head):
    m = head.mouth
    ym = mouth_line_y(x, m)
    hu, hl = lip_heights(x, m)
    fade = np.sqrt(np.clip(1.0 - (x / m.corner_x) ** 2, 0.0, 1.0))
    vu = (y - ym) / np.maximum(hu, 0.05)
    vl = (ym - y) / np.maximum(hl, 0.05)
    # upper lip: rises from the mouth line to the vermilion border, then the
    # skin above recedes towards the nose
    above_u = np.where(vu > 1.0, np.exp(-(((vu - 1.0) * hu) / 0.38) ** 2), 1.0)
    roll_u = 0.1 * np.exp(-(((vu - 1.0) * hu) / 0.07) ** 2)
    upper = m.upper_full * fade ** 0.7 * (smoothstep(0.0, 0.6, vu) * above_u + roll_u)
    below_l = np.where(vl > 1.0, np.exp(-(((vl - 1.0) * hl) / 0.45) ** 2), 1.0)
    lower = m.lower_full * fade ** 0.6 * smoothstep(0.0, 0.5, vl) * (1.0 - 0.2 * smoothstep(0.5, 1.0, vl)) * below_l
    lip = np.where(y >= ym, upper, lower)
    crease = -m.crease_depth * np.exp(-((y - ym) / 0.09) ** 2) * \
        smoothstep(m.corner_x + 0.15, m.corner_x - 0.3, np.abs(x))
    dimple = -0.12 * bump(ellipse_r2(np.abs(x), y, m.corner_x + 0.05, mouth_line_y(m.corner_x, m), 0.35, 0.35))
    return lip + crease + dimple


FACE_RELIEF = (brow_ridge, eye_sockets, cheekbones, temples, chin, nose, philtrum, lips)


def face_mask(p):
    """Keeps face-chart features off the back of the head."""
    return smoothstep(0.5, 3.5, p[..., 2])


def face_relief(p0, head):
    x, y = p0[..., 0], p0[..., 1]
    return face_mask(p0) * sum(f(x, y, head) for f in FACE_RELIEF)


# --------------------------------------------------------------------------
# eyes


def eye_centre(head, side):
    return np.array(head.eye.centre) * np.array([side, 1.0, 1.0])


def shell_radius(dirs, head, side):
    """Ray exit radius of the lid shell round one eyeball (falls away outside)."""
    oc = eye_centre(head, side) - RAY_ORIGIN
    t_ca = dirs @ oc
    q2 = np.maximum(oc @ oc - t_ca ** 2, 0.0)
    rho = head.eye.radius + head.eye.lid_thickness
    disc = rho * rho - q2
    return np.where(disc > 0.0, t_ca + np.sqrt(np.maximum(disc, 0.0)), t_ca - 3.0 * (np.sqrt(q2) - rho))


def lid_profile(t, a, b):
    peak = a / (a + b)
    return (t ** a * (1.0 - t) ** b) / (peak ** a * (1.0 - peak) ** b)


def fissure_lids(head, count=101):
    """Upper and lower lid margins of the left fissure in the face chart,
    each from the inner corner to the outer one."""
    e = head.eye
    inner, outer = np.array(e.inner), np.array(e.outer)
    chord = outer - inner
    up = np.array([-chord[1], chord[0]]) / np.linalg.norm(chord)
    t = np.linspace(0.0, 1.0, count)[:, None]
    upper = inner + t * chord + e.upper * lid_profile(t, 0.85, 1.15) * up
    lower = inner + t * chord - e.lower * lid_profile(t, 1.2, 0.9) * up
    return upper, lower


def fissure_centre(head):
    e = head.eye
    mid = 0.5 * (np.array(e.inner) + np.array(e.outer))
    return mid + np.array([0.0, 0.5 * (e.upper - e.lower)])


class PolarRegion:
    """A star-shaped region of directions, in gnomonic coordinates round its centre.

    r is the radius normalised by the outline's (1 on the outline), alpha the
    polar angle; both are smooth so the region can be warped and lined."""

    def __init__(self, centre_dir, outline_dirs):
        self.centre = centre_dir
        self.e1 = normalize(np.cross(UP, centre_dir))
        self.e2 = np.cross(centre_dir, self.e1)
        u, w = self.plane(outline_dirs)
        alpha = np.arctan2(w, u)
        order = np.argsort(alpha)
        self.alpha = alpha[order]
        self.rho = np.hypot(u, w)[order]

    def plane(self, dirs):
        depth = np.maximum(dirs @ self.centre, 1e-3)
        return (dirs @ self.e1) / depth, (dirs @ self.e2) / depth

    def outline_radius(self, alpha):
        return np.interp(alpha, self.alpha, self.rho, period=2.0 * np.pi)

    def polar(self, dirs):
        u, w = self.plane(dirs)
        alpha = np.arctan2(w, u)
        r = np.hypot(u, w) / self.outline_radius(alpha)
        return np.where(dirs @ self.centre > 0.2, r, np.inf), alpha

    def direction(self, r, alpha):
        rho = r * self.outline_radius(alpha)
        return self.from_plane(rho * np.cos(alpha), rho * np.sin(alpha))

    def from_plane(self, u, w):
        return normalize(self.centre + u[..., None] * self.e1 + w[..., None] * self.e2)


class Fissure:
    """An eye opening: the directions between the two lid margins.

    Inside, `depth` runs from 0 on either margin to 1 on the midline between
    them.  The skin rolls over the margin into the opening and ends just
    outside the eyeball; the samples deeper in are cut out as the hole."""

    def __init__(self, centre_dir, upper_dirs, lower_dirs):
        self.region = PolarRegion(centre_dir, np.concatenate([upper_dirs, lower_dirs[::-1]]))
        self.upper = self.sorted_lid(upper_dirs)
        self.lower = self.sorted_lid(lower_dirs)
        self.u_min = max(self.upper[0][0], self.lower[0][0])
        self.u_max = min(self.upper[0][-1], self.lower[0][-1])
        self.widest = 0.5 * np.max(self.upper[1] - np.interp(self.upper[0], *self.lower))

    def sorted_lid(self, dirs):
        u, w = self.region.plane(dirs)
        order = np.argsort(u)
        return u[order], w[order]

    def margins(self, u):
        """Plane w of the upper and lower margins at u."""
        return np.interp(u, *self.upper), np.interp(u, *self.lower)

    def openness(self, u):
        """1 where the almond is at its widest, falling to 0 at the corners."""
        top, bottom = self.margins(u)
        return 0.5 * (top - bottom) / self.widest

    def locate(self, dirs, margin=0.0):
        """Mask of the directions inside (or within `margin` in the plane of),
        their depth, upper-half flag and plane coordinate u."""
        u, w = self.region.plane(dirs)
        top, bottom = self.margins(u)
        mid = 0.5 * (top + bottom)
        inside = (u > self.u_min - margin) & (u < self.u_max + margin) & (w < top + margin) & \
                 (w > bottom - margin) & (dirs @ self.region.centre > 0.2)
        upper = w >= mid
        half = np.maximum(np.where(upper, top - mid, mid - bottom), 1e-9)
        return inside, 1.0 - np.abs(w - mid) / half, upper, u


def fissure_requests(head):
    requests = {}
    upper, lower = fissure_lids(head)
    for side in (1, -1):
        sign = np.array([side, 1.0])
        requests["fissure_centre", side] = ChartPoints("front", fissure_centre(head) * sign)
        requests["fissure_upper", side] = ChartPoints("front", upper * sign)
        requests["fissure_lower", side] = ChartPoints("front", lower * sign)
    return requests


class RadialWarp:
    """Moves samples along the region's radial lines so their density follows
    `density(r)`; identity from r_out on, so the grid stays a bijection."""

    def __init__(self, region, density, r_out):
        self.region, self.r_out = region, r_out
        r = np.linspace(0.0, r_out, 2001)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (density(r[1:]) + density(r[:-1])) * np.diff(r))])
        self.grid_r = cum * (r_out / cum[-1])
        self.true_r = r

    def apply(self, dirs):
        r, alpha = self.region.polar(dirs)
        inside = r < self.r_out
        moved = self.region.direction(np.interp(r[inside], self.grid_r, self.true_r), alpha[inside])
        out = dirs.copy()
        out[inside] = moved
        return out


LID_ROLL = 0.22  # fissure depth over which the skin rolls over the lid margin


def fissure_density(r):
    return 1.0 + 1.2 * np.exp(-((r - 1.0) / 0.08) ** 2)


def lid_roll(depth, upper, u, fissure, head, side):
    """Skin rolling from the lid margin (depth 0) into the opening, to end
    just outside the eyeball at depth LID_ROLL: the rim of the eye hole."""
    e = head.eye
    centre = eye_centre(head, side)
    top, bottom = fissure.margins(u)
    margin_dir = fissure.region.from_plane(u, np.where(upper, top, bottom))
    margin = outer_surface(margin_dir, head)
    on_globe = centre + (e.radius + e.rim_gap) * normalize(margin - centre)
    # towards the corners there is no globe behind the opening: end the roll
    # straight behind the margin, so the opening shows right up to its ends
    behind = margin - 0.3 * margin_dir
    corner = (1.0 - smoothstep(0.15, 0.6, fissure.openness(u)))[..., None]
    rim = on_globe + (behind - on_globe) * corner
    s = np.clip(depth / LID_ROLL, 0.0, 1.0)[..., None]
    # bulge towards the head's inside first, for a rounded margin
    control = margin - 0.5 * np.linalg.norm(margin - rim, axis=-1, keepdims=True) * margin_dir
    roll = (1 - s) ** 2 * margin + 2 * s * (1 - s) * control + s * s * rim
    return outside_sphere(roll, centre, e.radius + e.rim_gap)


def outside_sphere(p, centre, radius):
    """Points pushed radially out of a sphere they fall into."""
    q = p - centre
    dist = np.linalg.norm(q, axis=-1, keepdims=True)
    return centre + q * np.maximum(dist, radius) / np.maximum(dist, 1e-9)


# --------------------------------------------------------------------------
# ears


def ear_frame(ear):
    """Unit vectors (in the (z, y) side chart) of the ear's back and up axes."""
    up = np.array([-math.sin(ear.tilt), math.cos(ear.tilt)])
    back = np.array([-math.cos(ear.tilt), -math.sin(ear.tilt)])
    return back, up


def ear_coords(p0, ear):
    back, up = ear_frame(ear)
    q = side_chart(p0) - np.array(ear.pivot)
    return q @ back, q @ up


def ear_chart_point(s, w, ear):
    back, up = ear_frame(ear)
    return np.array(ear.pivot) + np.multiply.outer(s, back) + np.multiply.outer(w, up)


def ear_outline_radius(beta, ear):
    lobe = smoothstep(0.0, -0.9, np.sin(beta))
    half_width = ear.half_width + (ear.half_width_lobe - ear.half_width) * lobe
    return 1.0 / np.sqrt((np.cos(beta) / half_width) ** 2 + (np.sin(beta) / ear.half_height) ** 2)


def ear_polar(s, w, ear):
    ds, dw = s - ear.centre[0], w - ear.centre[1]
    beta = np.arctan2(dw, ds)
    return np.hypot(ds, dw) / ear_outline_radius(beta, ear), beta


def ear_protrusion(s, w, ear):
    """How far (cm) the ear stands out from the head at ear coords (s, w)."""
    r, _ = ear_polar(s, w, ear)
    lobe = smoothstep(-1.4, -2.4, w)          # the soft lower part has no rim
    rim = 1.0 - lobe
    flap = smoothstep(-0.25, 2.0, s) * (1.0 - 0.35 * lobe)
    concha_r2 = ellipse_r2(s, w, 1.0, -0.4, 0.8, 1.05)
    bowl = 1.0 - 0.85 * bump(concha_r2)
    # ridges and grooves at least a grid spacing wide, so they are resolved
    helix = 0.22 * np.exp(-((r - 0.87) / 0.12) ** 2) * rim
    scapha = -0.1 * np.exp(-((r - 0.72) / 0.1) ** 2) * rim * smoothstep(0.3, 1.2, s)
    antihelix = 0.2 * np.exp(-((np.sqrt(concha_r2) - 1.35) / 0.22) ** 2) * smoothstep(-1.5, -0.6, w)
    edge = 1.0 - smoothstep(0.93, 1.3, r)
    height = ear.protrusion * edge * (flap * bowl + (helix + scapha + antihelix) * smoothstep(-0.2, 0.8, s))
    canal = -0.5 * bump(ellipse_r2(s, w, 0.45, -0.3, 0.3, 0.35))
    tragus = 0.55 * bump(ellipse_r2(s, w, 0.12, -0.35, 0.32, 0.5))
    return height + canal + tragus


def ear_offset(p0, head, side):
    """Displacement of base points by one ear: out, and leaning away from the
    attachment so the rim overhangs the scalp (the lobe stays attached)."""
    ear = head.ear
    s, w = ear_coords(p0, ear)
    on_side = smoothstep(2.0, 4.0, side * p0[..., 0])
    h = ear_protrusion(s, w, ear) * on_side
    back, up = ear_frame(ear)
    away = np.stack([s + 0.6, 0.5 * (w + 0.3)], -1)
    away = away / np.maximum(np.linalg.norm(away, axis=-1, keepdims=True), 1e-6)
    chart_dir = away[..., :1] * back + away[..., 1:] * up          # (z, y)
    lean = ear.lean * smoothstep(-1.2, 0.2, w) * np.clip(h, 0.0, None)
    out = np.zeros(p0.shape)
    out[..., 0] = side * h
    out[..., 2] = lean * chart_dir[..., 0]
    out[..., 1] = lean * chart_dir[..., 1]
    return out


# --------------------------------------------------------------------------
# the skin surface as a function of direction


def outer_surface(dirs, head):
    """Skin outside the fissures: base + relief + lid shells + ears."""
    p0 = base_point(dirs, head)
    radius = np.linalg.norm(p0 - RAY_ORIGIN, axis=-1) + face_relief(p0, head)
    for side in (1, -1):
        radius = smax(radius, shell_radius(dirs, head, side), 0.25)
    p = RAY_ORIGIN + radius[..., None] * dirs
    for side in (1, -1):
        p = p + ear_offset(p0, head, side)
    return p


def skin_surface(dirs, head, fissures):
    """Skin points; the roll depth (0 outside the fissures, for the texture);
    which samples fall in the eye holes; and, round the fissures, where a
    sample would lie on the hole's rim."""
    p = outer_surface(dirs, head)
    shape = dirs.shape[:-1]
    roll, hole, rim = np.zeros(shape), np.zeros(shape, bool), np.full(shape + (3,), np.nan)
    for side, fissure in fissures.items():
        inside, depth, upper, u = fissure.locate(dirs)
        near = fissure.locate(dirs, margin=0.05)[0]
        rolled = np.clip(depth, 0.0, LID_ROLL)
        p[inside] = lid_roll(rolled[inside], upper[inside], u[inside], fissure, head, side)
        rim[near] = lid_roll(np.full(near.sum(), LID_ROLL), upper[near], u[near], fissure, head, side)
        roll[inside] = rolled[inside]
        # the grid is too coarse for the thin ends: cut every sample there
        hole |= inside & (depth >= LID_ROLL * smoothstep(0.15, 0.45, fissure.openness(u)))
    return p, roll, hole, rim


# --------------------------------------------------------------------------
# sampling grid


def band(t, lo, hi, ramp):
    """1 inside [lo, hi], fading to 0 over `ramp` outside."""
    return smoothstep(lo - ramp, lo, t) * smoothstep(hi + ramp, hi, t)


# (low, high, edge length): finer rows across the eyes, the lips and the nose base
FACE_ROW_BANDS = ((0.3, 2.05, 0.11), (-6.9, -4.2, 0.16), (-4.2, -2.3, 0.21))
# (low, high, edge length) in |phi|: finer columns across the eyes and ears
COLUMN_BANDS = ((0.17, 0.42, 0.16), (1.1, 1.95, 0.22))


def banded_spacing(t, base, bands, ramp):
    spacing = np.full_like(t, base)
    for lo, hi, fine in bands:
        spacing = np.minimum(spacing, base + (fine - base) * band(t, lo, hi, ramp))
    return spacing


def row_spacing(y):
    """Target edge length (cm) down the front of the face, by height."""
    face = banded_spacing(y, 0.3, FACE_ROW_BANDS, 0.2)
    coarse = np.maximum(smoothstep(5.0, 8.0, y), smoothstep(-10.0, -10.7, y))
    return face + (0.55 - face) * coarse


def side_row_spacing(y):
    """Target edge length round the sides: fine over the ears only."""
    return 0.55 - 0.33 * band(y, -5.0, 2.5, 1.5)


def column_spacing(phi):
    a = np.abs(phi)
    return banded_spacing(a, 0.3, COLUMN_BANDS, 0.05) + 0.5 * smoothstep(2.0, 2.3, a)


def resample(param, speed, spacing):
    """Parameter nodes about `spacing` apart for a curve moving at `speed`."""
    integrand = speed / spacing
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(param))])
    count = max(int(round(cum[-1])), 4)
    return np.interp(np.linspace(0.0, cum[-1], count + 1), cum, param)


def meridian_bottom(phi, head):
    """Polar angle where each meridian of the base reaches the neck cut."""
    lo = np.full(phi.shape, 1.9)
    hi = np.full(phi.shape, 3.1)
    for _ in range(22):
        mid = 0.5 * (lo + hi)
        below = base_point(directions(phi, mid), head)[..., 1] < NECK_BOTTOM_Y
        hi = np.where(below, mid, hi)
        lo = np.where(below, lo, mid)
    return 0.5 * (lo + hi)


NECK_START = 2.1   # polar angle below which all meridians share their rows


def meridian_theta(theta, bottom, front_bottom):
    """Stretch the neck part of a meridian so it ends at its own bottom."""
    stretch = (bottom - NECK_START) / (front_bottom - NECK_START)
    return np.where(theta > NECK_START, NECK_START + (theta - NECK_START) * stretch, theta)


def row_angles(head, front_bottom):
    """Row polar angles (front meridian) dense enough for the front, sides and back."""
    theta = np.linspace(1e-3, front_bottom, 3000)
    density = np.zeros_like(theta)
    meridians = ((0.0, row_spacing), (0.5 * np.pi, side_row_spacing), (np.pi, side_row_spacing))
    bottoms = meridian_bottom(np.array([phi for phi, _ in meridians]), head)
    for (phi, spacing), bottom in zip(meridians, bottoms):
        th = meridian_theta(theta, bottom, front_bottom)
        p = base_point(directions(np.full_like(theta, phi), th), head)
        speed = np.linalg.norm(np.gradient(p, theta, axis=0), axis=-1)
        density = np.maximum(density, speed / spacing(p[..., 1]))
    return resample(theta, density, 1.0)[1:]


def column_angles(head):
    phi = np.linspace(-np.pi, np.pi, 3000)
    speed = np.zeros_like(phi)
    for th in (1.45, 1.75):
        p = base_point(directions(phi, np.full_like(phi, th)), head)
        speed = np.maximum(speed, np.linalg.norm(np.gradient(p, phi, axis=0), axis=-1))
    return resample(phi, speed, column_spacing(phi))[:-1]


def grid_directions(head):
    """Sample directions, shape (rows, columns, 3); row 0 is just below the
    crown pole, the last row lies on the horizontal neck cut."""
    front_bottom = meridian_bottom(np.zeros(1), head)[0]
    rows = row_angles(head, front_bottom)
    columns = column_angles(head)
    bottoms = meridian_bottom(columns, head)
    theta = meridian_theta(rows[:, None], bottoms[None, :], front_bottom)
    return directions(np.broadcast_to(columns[None, :], theta.shape), theta)


def fissures_of(solved):
    return {side: Fissure(solved["fissure_centre", side][0], solved["fissure_upper", side],
                          solved["fissure_lower", side]) for side in (1, -1)}


def ear_outline_chart(ear, radius=1.0, count=160):
    beta = np.linspace(-np.pi, np.pi, count, endpoint=False)
    rho = radius * ear_outline_radius(beta, ear)
    return ear_chart_point(ear.centre[0] + rho * np.cos(beta), ear.centre[1] + rho * np.sin(beta), ear)


def ear_requests(head):
    requests = {}
    for side in (1, -1):
        requests["ear_centre", side] = ChartPoints("side", ear_chart_point(*head.ear.centre, head.ear), side)
        requests["ear_outline", side] = ChartPoints("side", ear_outline_chart(head.ear), side)
    return requests


def ear_regions(solved):
    return {side: PolarRegion(solved["ear_centre", side][0], solved["ear_outline", side]) for side in (1, -1)}


def ear_density(r):
    """Finer sampling over the whole ear, finest across the rim and its fall."""
    return 1.0 + 0.8 * (1.0 - smoothstep(1.0, 1.35, r)) + 1.2 * np.exp(-((r - 1.05) / 0.2) ** 2)


def warp_grid(dirs, fissures, ears):
    for fissure in fissures.values():
        dirs = RadialWarp(fissure.region, fissure_density, 1.8).apply(dirs)
    for region in ears.values():
        dirs = RadialWarp(region, ear_density, 2.4).apply(dirs)
    return dirs


# --------------------------------------------------------------------------
# meshes


@dataclasses.dataclass
class Part:
    vertices: np.ndarray
    uvs: np.ndarray
    faces: list            # list of (material, v_idx array (n, k), vt_idx array (n, k))


def quad_corners(rows, cols):
    """Grid indices (row, col) of the four corners of every quad, shape
    (rows - 1, cols, 4), wound for outward normals: down the meridian first,
    then towards +phi.  Columns wrap round; rows stop at the neck."""
    r, c = np.meshgrid(np.arange(rows - 1), np.arange(cols), indexing="ij")
    nxt = (c + 1) % cols
    corner_rows = np.stack([r, r + 1, r + 1, r], -1)
    corner_cols = np.stack([c, c, nxt, nxt], -1)
    return corner_rows, corner_cols


def opening_quads(hole, corner_rows, corner_cols):
    """Quads to cut out for the eye holes: those touching a hole sample, grown
    until each hole's rim is a simple loop (no vertex with cut quads on two
    opposite corners only, no kept quad cut off on all sides)."""
    cut = hole[corner_rows, corner_cols].any(-1)
    while True:
        nw, ne = np.roll(cut, 1, 1)[:-1], cut[:-1]
        sw, se = np.roll(cut, 1, 1)[1:], cut[1:]
        pinch = (nw & se & ~ne & ~sw) | (ne & sw & ~nw & ~se)
        island = ~cut[1:-1] & cut[:-2] & cut[2:] & np.roll(cut, 1, 1)[1:-1] & np.roll(cut, -1, 1)[1:-1]
        if not pinch.any() and not island.any():
            return cut
        grown = cut.copy()
        rows_p, cols_p = np.nonzero(pinch)          # vertex (j + 1, i) sits between quad rows j, j + 1
        for dr in (0, 1):
            for dc in (0, -1):
                grown[rows_p + dr, (cols_p + dc) % cut.shape[1]] = True
        grown[1:-1] |= island
        cut = grown


def skin_part(points, pole, hole, rim):
    """The skin: a quad grid closed by a fan at the crown pole, open at the
    neck, with the eye holes cut out and their rims moved onto the edge of
    the lid roll.  Vertex 0 is the pole; grid vertices follow row by row,
    unused ones (inside the holes) left out.  UVs are the grid indices."""
    rows, cols = points.shape[:2]
    corner_rows, corner_cols = quad_corners(rows, cols)
    cut = opening_quads(hole, corner_rows, corner_cols)
    kept = ~cut
    on_rim = np.zeros((rows, cols), bool)
    on_rim[corner_rows[cut], corner_cols[cut]] = True
    used = np.zeros((rows, cols), bool)
    used[corner_rows[kept], corner_cols[kept]] = True
    on_rim &= used
    points = np.where(on_rim[..., None], rim, points)

    index = np.full((rows, cols), -1)
    index[used] = 1 + np.arange(used.sum())
    vertices = np.concatenate([pole[None, :], points[used]])
    quads_v = index[corner_rows, corner_cols][kept]
    uv_index = corner_rows * (cols + 1) + np.where(corner_cols == 0, np.where(
        np.arange(4) >= 2, cols, 0), corner_cols)
    quads_t = uv_index[kept]
    fan_v = np.stack([np.zeros(cols, int), index[0], np.roll(index[0], -1)], -1)
    fan_t = np.stack([rows * (cols + 1) + np.arange(cols), np.arange(cols), np.arange(cols) + 1], -1)

    u = np.arange(cols + 1) / cols
    v = 1.0 - (np.arange(rows) + 1.0) / rows
    grid_uv = np.stack(np.meshgrid(u, v), -1).reshape(-1, 2)
    pole_uv = np.stack([(np.arange(cols) + 0.5) / cols, np.ones(cols)], -1)
    return Part(vertices, np.concatenate([grid_uv, pole_uv]), [("skin", fan_v, fan_t), ("skin", quads_v, quads_t)])


EYE_RINGS_DEG = (9.0, 17.0, 24.0, 30.0)    # pupil and iris edges among them


def eyeball_part(centre, radius, longitudes=24, latitudes=14):
    """UV sphere whose pole looks +Z; the front rings carry pupil and iris."""
    back = np.linspace(EYE_RINGS_DEG[-1], 180.0, latitudes - len(EYE_RINGS_DEG) + 2)[1:-1]
    polar = np.radians(np.concatenate([EYE_RINGS_DEG, back]))
    az = np.arange(longitudes) * 2.0 * np.pi / longitudes
    ring = np.stack([np.sin(polar)[:, None] * np.cos(az), np.sin(polar)[:, None] * np.sin(az),
                     np.cos(polar)[:, None] * np.ones_like(az)], -1)
    vertices = np.concatenate([[[0, 0, 1.0]], ring.reshape(-1, 3), [[0, 0, -1.0]]]) * radius + centre
    n_rings = len(polar)
    vid = 1 + np.arange(n_rings * longitudes).reshape(n_rings, longitudes)
    nxt = np.roll(np.arange(longitudes), -1)
    uv = np.stack(np.meshgrid(np.arange(longitudes + 1) / longitudes, 1.0 - polar / np.pi), -1).reshape(-1, 2)
    uvs = np.concatenate([uv, [[0.5, 1.0], [0.5, 0.0]]])
    tid = np.arange(n_rings * (longitudes + 1)).reshape(n_rings, longitudes + 1)
    front_t, back_t = len(uv), len(uv) + 1
    last = len(vertices) - 1
    # winding: +phi around the +Z pole, then away from it, is outward
    fan_front = (np.stack([np.zeros(longitudes, int), vid[0], vid[0, nxt]], -1),
                 np.stack([np.full(longitudes, front_t), tid[0, :-1], tid[0, 1:]], -1))
    fan_back = (np.stack([np.full(longitudes, last), vid[-1, nxt], vid[-1]], -1),
                np.stack([np.full(longitudes, back_t), tid[-1, 1:], tid[-1, :-1]], -1))
    quads = [(np.stack([vid[k], vid[k + 1], vid[k + 1, nxt], vid[k, nxt]], -1),
              np.stack([tid[k, :-1], tid[k + 1, :-1], tid[k + 1, 1:], tid[k, 1:]], -1))
             for k in range(n_rings - 1)]
    material = ["eye_pupil", "eye_iris", "eye_iris", "eye_iris"] + ["eye_sclera"] * (n_rings - 4)
    faces = [(material[0],) + fan_front]
    faces += [(material[k + 1],) + quads[k] for k in range(n_rings - 1)]
    faces.append(("eye_sclera",) + fan_back)
    return Part(vertices, uvs, faces)


# --------------------------------------------------------------------------
# texture


def grid_attribute_sampler(attr, pole_value, size):
    """Bilinear lookup of per-vertex grid attributes at every texel, matching
    the UV layout of skin_part: u = column / cols, v = 1 - (row + 1) / rows,
    the crown pole at v = 1 (image row 0)."""
    rows, cols = attr.shape[:2]
    full = np.concatenate([np.broadcast_to(pole_value, (1, cols) + attr.shape[2:]), attr])
    full = np.concatenate([full, full[:, :1]], 1)          # the seam column again at u = 1
    centres = (np.arange(size) + 0.5) / size
    fu, fv = centres * cols, centres * rows                # fv indexes `full`, pole first
    i0 = np.minimum(fu.astype(int), cols - 1)
    j0 = np.minimum(fv.astype(int), rows - 1)
    du = (fu - i0)[None, :, None].astype(np.float32)
    dv = (fv - j0)[:, None, None].astype(np.float32)
    top = full[j0][:, i0] * (1 - du) + full[j0][:, i0 + 1] * du
    bottom = full[j0 + 1][:, i0] * (1 - du) + full[j0 + 1][:, i0 + 1] * du
    return top * (1 - dv) + bottom * dv


def value_noise(p, rng, octaves):
    """Smooth pseudo-random field: a sum of seeded plane waves."""
    total = np.zeros(p.shape[:-1], np.float32)
    for wavelength, amplitude in octaves:
        for _ in range(6):
            k = normalize(np.array([rng.gauss(0, 1) for _ in range(3)])) * (2 * np.pi / wavelength)
            total += amplitude * np.sin(p @ k.astype(np.float32) + np.float32(rng.uniform(0, 2 * np.pi)))
    return total


def lip_mask(x, y, head):
    m = head.mouth
    ym = mouth_line_y(x, m)
    hu, hl = lip_heights(x, m)
    margin = np.minimum(np.minimum(ym + hu - y, y - (ym - hl)), m.corner_x - np.abs(x))
    return np.clip(margin / 0.05 + 0.5, 0.0, 1.0)


def brow_curve(head, count=64):
    """Centreline (quadratic Bezier through the peak) and half-widths, left brow."""
    b = head.brow
    p0, p2 = np.array(b.inner), np.array(b.outer)
    p1 = 2.0 * np.array(b.peak) - 0.5 * (p0 + p2)
    t = np.linspace(0.0, 1.0, count)[:, None]
    line = (1 - t) ** 2 * p0 + 2 * t * (1 - t) * p1 + t * t * p2
    half = 0.5 * (b.inner_width + (b.outer_width - b.inner_width) * t[:, 0] ** 1.3)
    return line, half


def brow_mask(x, y, head, strands):
    """Tapered stroke with a flat medial end, streaked like hair."""
    line, half = brow_curve(head)
    q = np.stack([np.abs(x), y], -1)
    d = np.linalg.norm(q[:, None, :] - line[None, :, :], axis=-1) - half[None, :]
    dist = d.min(1)
    tangent = normalize(line[1] - line[0])
    behind_head = -((q - line[0]) @ tangent)
    dist = np.where(behind_head > 0.0, np.maximum(dist, behind_head), dist)
    # hairs run outwards and a little up: streaks across that direction
    across = (q @ np.array([-0.35, 0.94])) / 0.03
    streak = strands[np.floor(across).astype(int) % len(strands)]
    return np.clip(0.5 - dist / 0.04, 0.0, 1.0) * (0.6 + 0.4 * streak)


def nostril_mask(x, y, head):
    n = head.nose
    r2 = ellipse_r2(np.abs(x), y + 0.25 * (np.abs(x) - 0.7), 0.7 * n.ala[0], n.ala[1] - 0.4, 0.3, 0.16)
    return 0.8 * bump(r2)


def cheek_flush(x, y, head):
    cheeks = bump(ellipse_r2(np.abs(x), y, 3.8, -2.0, 2.8, 2.2))
    nose = bump(ellipse_r2(x, y, 0.0, -1.8, 1.2, 1.2))
    return 0.2 * cheeks + 0.25 * nose


def ear_flush(p, head):
    s, w = ear_coords(p, head.ear)
    r, _ = ear_polar(s, w, head.ear)
    return 0.5 * bump(r ** 2) * smoothstep(3.0, 5.0, np.abs(p[..., 0]))


def paint(colour, where, weight, target):
    """Blend `target` into the texels selected by `where` with weight(points).
    Returns the texels painted more than half over (a boolean image)."""
    idx = np.nonzero(where)
    w = np.clip(weight(idx), 0.0, 1.0)[:, None].astype(np.float32)
    colour[idx] += (np.asarray(target, np.float32) - colour[idx]) * w
    covered = np.zeros(where.shape, bool)
    covered[idx] = w[:, 0] > 0.5
    return covered


def paint_texture(points0, roll, head, rng):
    """RGB texture from the chart coordinates (and lid-roll depth) of the skin
    grid, and the label image of what was painted: red where lips are, green
    where brows are (the training example `facerig train-texture` takes)."""
    attr = np.concatenate([points0, roll[..., None]], -1).astype(np.float32)
    pole = np.append(base_point(UP[None, :], head)[0], 0.0).astype(np.float32)
    t = grid_attribute_sampler(attr, pole, TEXTURE_SIZE)
    p, depth = t[..., :3], t[..., 3]
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    face = z > 0.5
    tone = 1.0 + value_noise(p, rng, ((9.0, 0.007), (3.0, 0.005), (0.8, 0.003)))
    colour = np.array([0.86, 0.66, 0.54], np.float32) * tone[..., None]

    def chart(fn):
        return lambda idx: fn(x[idx], y[idx], head) * face_mask(p[idx])

    strands = np.array([rng.random() for _ in range(257)])
    paint(colour, face & (np.abs(x) < 7.0) & (y > -4.5) & (y < 0.6), chart(cheek_flush), (0.82, 0.5, 0.45))
    paint(colour, np.abs(x) > 3.0, lambda idx: ear_flush(p[idx], head), (0.82, 0.5, 0.45))
    paint(colour, face & (np.abs(x) < 2.0) & (y > -3.6) & (y < -2.0), chart(nostril_mask), (0.32, 0.17, 0.15))
    labels = np.zeros(colour.shape, np.uint8)
    labels[..., 0] = 255 * paint(colour, face & (np.abs(x) < 3.5) & (y > -8.0) & (y < -3.5), chart(lip_mask),
                                 (0.72, 0.3, 0.32))
    labels[..., 1] = 255 * paint(colour, face & (np.abs(x) < 6.5) & (y > 2.0) & (y < 5.0),
                                 chart(lambda a, b, h: brow_mask(a, b, h, strands)), (0.16, 0.1, 0.07))
    # the lid margin keeps the skin colour; deeper in, the roll turns red
    paint(colour, depth > 0.0, lambda idx: smoothstep(0.6 * LID_ROLL, LID_ROLL, depth[idx]), (0.45, 0.2, 0.2))
    return np.clip(colour * 255.0 + 0.5, 0, 255).astype(np.uint8), labels


def write_png(path, rgb):
    height, width = rgb.shape[:2]
    raw = b"".join(b"\x00" + rgb[row].tobytes() for row in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6))
                + chunk(b"IEND", b""))


# --------------------------------------------------------------------------
# landmarks


def nose_tip_direction(head, near):
    """Direction of the most anterior skin point, by a dense local search."""
    phi0, theta0 = angles(near)
    span = np.linspace(-0.08, 0.08, 81)
    pp, tt = np.meshgrid(phi0 + span * 0.3, theta0 + span)
    dirs = directions(pp, tt).reshape(-1, 3)
    return dirs[np.argmax(outer_surface(dirs, head)[:, 2])]


def landmark_chart_points(head):
    """Chart positions of the landmarks: paired ones on the subject's left."""
    e, n, m, b, ear = head.eye, head.nose, head.mouth, head.brow, head.ear
    hu, hl = lip_heights(np.zeros(1), m)
    corner = (m.corner_x, float(mouth_line_y(m.corner_x, m)))
    beta = math.radians(-100.0)
    lobe = np.array(ear.centre) + 1.12 * ear_outline_radius(beta, ear) * np.array([math.cos(beta), math.sin(beta)])
    paired = {
        "eye_outer": ("front", e.outer), "eye_inner": ("front", e.inner),
        "nose_wing": ("front", (n.ala[0] + 0.95 * n.ala_r[0], n.ala[1])),
        "mouth_corner": ("front", corner), "lip_corner": ("front", corner),
        "brow_inner": ("front", b.inner), "brow_outer": ("front", b.outer),
        # skin just in front of the tragus, and the lowest lobe-cheek junction
        "ear_root": ("side", ear_chart_point(-0.3, -0.35, ear)),
        "jaw_hinge": ("side", ear_chart_point(lobe[0], lobe[1], ear)),
    }
    middle = {
        "lip_upper_center": (0.0, m.y + float(hu[0])),
        "lip_lower_center": (0.0, m.y - float(hl[0])),
        "nose_tip_guess": (0.0, n.tip_y),
    }
    return paired, middle


def landmark_requests(head):
    paired, middle = landmark_chart_points(head)
    requests = {}
    for name, (chart, point) in paired.items():
        for suffix, side in (("_L", 1), ("_R", -1)):
            mirrored = (point[0] * side, point[1]) if chart == "front" else tuple(point)
            requests[name + suffix] = ChartPoints(chart, mirrored, side)
    for name, point in middle.items():
        requests[name] = ChartPoints("front", point)
    return requests


LANDMARK_ORDER = (
    "mouth_corner_L", "mouth_corner_R", "eye_outer_L", "eye_outer_R", "eye_inner_L", "eye_inner_R",
    "nose_tip", "nose_wing_L", "nose_wing_R", "ear_root_L", "ear_root_R", "jaw_hinge_L", "jaw_hinge_R",
    "brow_inner_L", "brow_inner_R", "brow_outer_L", "brow_outer_R", "lip_upper_center",
    "lip_lower_center", "lip_corner_L", "lip_corner_R")


def landmarks(head, solved, skin_vertices, scale):
    dirs = dict(solved, nose_tip=nose_tip_direction(head, solved["nose_tip_guess"][0])[None, :])
    names = list(LANDMARK_ORDER)
    points = outer_surface(np.concatenate([dirs[k] for k in names]), head) * scale
    result = {}
    for name, p in zip(names, points):
        nearest = int(np.argmin(np.linalg.norm(skin_vertices - p, axis=1)))
        result[name] = {"xyz": [round(float(c), 5) for c in p], "vertex": nearest}
    return result


# --------------------------------------------------------------------------
# output


MATERIALS = {
    "eye_sclera": (0.92, 0.9, 0.86),
    "eye_iris": (0.28, 0.17, 0.09),
    "eye_pupil": (0.02, 0.02, 0.02),
}


def write_mtl(path, texture_name):
    lines = ["# sample head materials", "newmtl skin", "Ka 0 0 0", "Kd 1 1 1", "Ks 0.1 0.1 0.1",
             "Ns 20", "illum 2", "map_Kd " + texture_name, ""]
    for name, kd in MATERIALS.items():
        lines += ["newmtl " + name, "Ka 0 0 0", "Kd %.3f %.3f %.3f" % kd, "Ks 0.5 0.5 0.5", "Ns 200", "illum 2", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def format_rows(prefix, array, fmt):
    return "\n".join(prefix + " " + " ".join(fmt % c for c in row) for row in array.tolist())


def write_obj(path, mtl_name, parts):
    """parts: list of (object name, Part); indices written 1-based, v/vt."""
    out = ["# sample head generated by make_sample_head.py (cm, +Y up, face +Z)", "mtllib " + mtl_name]
    v_base = t_base = 0
    for name, part in parts:
        out.append("o " + name)
        out.append("s 1")
        out.append(format_rows("v", part.vertices, "%.5f"))
        out.append(format_rows("vt", part.uvs, "%.6f"))
        current = None
        for material, fv, ft in part.faces:
            if material != current:
                out.append("usemtl " + material)
                current = material
            idx = np.stack([fv + v_base + 1, ft + t_base + 1], -1)
            out.append("\n".join("f " + " ".join("%d/%d" % tuple(c) for c in face) for face in idx.tolist()))
        v_base += len(part.vertices)
        t_base += len(part.uvs)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def build(out_dir, seed):
    variation = variation_for_seed(seed)
    head = build_head(variation)
    check_star_shaped(head)
    scale = np.array(head.scale)
    solved = solve_charts({**fissure_requests(head), **ear_requests(head), **landmark_requests(head)}, head)
    fissures = fissures_of(solved)
    dirs = warp_grid(grid_directions(head), fissures, ear_regions(solved))
    points, roll, hole, rim = skin_surface(dirs, head, fissures)
    pole = outer_surface(UP[None, :], head)[0]
    skin = skin_part(points * scale, pole * scale, hole, rim * scale)

    eye_radius = head.eye.radius * float(scale.min())
    eyes = [eyeball_part(eye_centre(head, side) * scale, eye_radius) for side in (1, -1)]

    os.makedirs(out_dir, exist_ok=True)
    write_obj(os.path.join(out_dir, "sample_head.obj"), "sample_head.mtl",
              [("skin", skin), ("eyeball_L", eyes[0]), ("eyeball_R", eyes[1])])
    write_mtl(os.path.join(out_dir, "sample_head.mtl"), "sample_head_color.png")
    rng = random.Random(seed * 7919 + 1)
    texture, labels = paint_texture(base_point(dirs, head), roll, head, rng)
    write_png(os.path.join(out_dir, "sample_head_color.png"), texture)
    write_png(os.path.join(out_dir, "sample_head_labels.png"), labels)
    marks = landmarks(head, solved, skin.vertices, scale)
    with open(os.path.join(out_dir, "sample_head.landmarks.json"), "w") as f:
        json.dump({"mesh": "sample_head.obj", "units": "cm", "landmarks": marks}, f, indent=1)
    return skin, eyes


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out_dir")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    skin, eyes = build(args.out_dir, args.seed)
    n_faces = sum(len(f[1]) for f in skin.faces)
    print("skin: %d vertices, %d faces; eyeballs: %d vertices" % (
        len(skin.vertices), n_faces, sum(len(e.vertices) for e in eyes)))


if __name__ == "__main__":
    main()
