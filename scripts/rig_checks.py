"""The muscle rig's checks (issue 4): does each expression do what it says?

Usage:
  /usr/bin/python3 scripts/rig_checks.py HEAD.obj [HEAD.obj ...] [--presets P.json] [--json OUT.json]
  /usr/bin/python3 scripts/rig_checks.py --ict-seeds 7000-7004 [--shared ../shared]

For every head: detect the landmarks (colour from the OBJ's texture), build
the rig, pose each preset at full strength and measure, in % of the
inter-ocular distance (IOD, outer eye corners):
  smile        both mouth corners move up and outwards, each by >= 3 % IOD
  mouth_open   the chin goes down by what the jaw's turn says (the lower lip
               centre follows the rigid turn about the hinge axis within 10 %)
  surprise     every brow landmark rises (>= 1 % IOD)
  anger        both inner brows go down and towards the midline
  disgust      the upper lip centre and both nose wings rise
  blink        each eye with an opening closes: largest gap between the lids'
               rims <= 1 % IOD, no lid vertex ends inside the eyeball, and
               no eyeball vertex seen through the opening at rest shows
               through the closed lid (the lid's skin nearer the eye's
               centre, along the ray through the vertex, by more than 1 %
               of the eyeball's radius: its triangles are chords, and a
               cornea bulges past the sphere); an eye with a fitted eyeball
               part but no opening found fails
  still        back of the head, ears and neck move < 0.1 % IOD in every preset
  eyes_still   the eyeballs (separate parts with a third or more of their
               vertices inside an eye's fitted eyeball sphere, and half within
               1.1 of its radius) do not move in any preset
  no_flip      no skin triangle turns over in any preset
  blink_during (only with --with-blink) every expression with a full blink
               on top still closes the lids (<= 1 % IOD) and folds nothing
  arkit_no_flip (only with --with-arkit) no skin triangle turns over in any
               of native/data/arkit.json's shapes (the add-on's ARKit keys;
               the rig is then built for them too, as the add-on builds it)
  blink_way    (only with --with-blink-way) no skin triangle turns over on
               the way: both eyes blinked by 0.05, 0.1, ... 0.95
  symmetry     (only with --symmetric, for a mirror-symmetric head such as
               ICT's neutral) symmetric presets move mirror vertices alike
               (<= 1 % IOD; vertices without a mirror vertex within 0.5 %
               IOD are left out)
With --jitter S every vertex first moves by Gaussian noise of S times the
head's bounding box diagonal (seeded by --seed; copies of one position alike),
as a scan's noise would. A head the rig refuses (facerig_native.InputError)
fails a check of its own, "build", and the others still run.
Prints one line per head and check; exits 1 when any check fails (2 on bad
arguments). The same functions back blender_tests/test_rig.py.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
PRESETS = os.path.join(REPO, "native", "data", "presets.json")
ARKIT = os.path.join(REPO, "native", "data", "arkit.json")
SYMMETRIC_PRESETS = ("smile", "surprise", "anger", "fear", "sadness", "disgust", "blink", "mouth_open")


def native():
    """The built module ($FACERIG_BUILD_DIR or build, /python), imported on first use."""
    module_dir = os.path.join(os.environ.get("FACERIG_BUILD_DIR", os.path.join(REPO, "build")), "python")
    if module_dir not in sys.path:
        sys.path.insert(0, module_dir)
    import facerig_native
    return facerig_native


def jittered(vertices, share, seed):
    """(V, 3) positions -> the same moved by Gaussian noise of sigma `share`
    of their bounding box's diagonal, seeded: a scan's noise. Copies of one
    position (seams, welded shells) move alike, so the surface stays closed
    where it was."""
    v = np.asarray(vertices, float)
    size = float(np.linalg.norm(v.max(axis=0) - v.min(axis=0)))
    # the weld's own tolerance (topology.cpp: 1e-7 of the size)
    _, position = np.unique(np.round(v / (1e-7 * size)), axis=0, return_inverse=True)
    noise = np.random.default_rng(seed).normal(0.0, share * size, (int(position.max()) + 1, 3))
    return v + noise[position.ravel()]


class Head:
    """A head with its landmarks and rig: everything the checks look at."""

    def __init__(self, path, presets_path=PRESETS, jitter=0.0, seed=1, arkit=False):
        fn = native()
        m = fn.read_obj(path, load_images=True)
        self.name = os.path.basename(path)
        self.rest = jittered(m["vertices"], jitter, seed) if jitter else m["vertices"]
        self.triangles = m["triangles"]
        self.detection = fn.detect_landmarks(self.rest, self.triangles, uvs=m.get("corner_uvs"),
                                             triangle_materials=m["triangle_material"], images=m.get("images"))
        with open(presets_path) as f:
            presets_text = f.read()
        # (the rig is made to pose the presets checked here without folds, and
        # with arkit the ARKit shapes, as the add-on does when it keys them)
        tables = [presets_text]
        if arkit:
            with open(ARKIT) as f:
                tables.append(f.read())
        self.rig = fn.build_rig(self.rest, self.triangles, self.detection, presets=tables)
        fields = fn.surface_fields(self.rest, self.triangles)
        self.part = fields["part"]
        self.skin = self.part == np.bincount(self.part).argmax()
        # the skin as modelled, without the shells and lashes welded onto it
        piece = fields["piece"]
        self.skin_proper = self.skin & (piece == np.bincount(piece[self.skin]).argmax())
        self.presets = {p["name"]: p["controls"] for p in fn.parse_presets(presets_text)}
        frame = self.detection["frame"]
        self.left, self.up, self.front = (np.asarray(frame[k], float) for k in ("left", "up", "front"))
        self.nose = np.asarray(frame["nose_tip"], float)
        self.width = float(frame["width"])
        self.iod = float(np.linalg.norm(self.point("eye_outer_L") - self.point("eye_outer_R")))
        self._posed = {}
        self._skin_triangles = None

    def mark(self, name):
        """The landmark as the rig has it ({'xyz', 'vertex'}: the detected
        vertex, or the skin vertex nearest the rig's estimate where it
        estimated or mirror-averaged it), else None."""
        found = self.detection["landmarks"].get(name)
        placed = self.rig.landmarks.get(name)
        if placed is None or (found is not None and placed["how"] == "detected"):
            return found
        skin = np.nonzero(self.skin)[0]
        v = int(skin[np.argmin(np.linalg.norm(self.rest[skin] - placed["xyz"], axis=1))])
        return {"xyz": self.rest[v], "vertex": v}

    def point(self, name):
        return np.asarray(self.mark(name)["xyz"], float)

    def skin_triangles(self):
        """The skin's triangles, their normals at rest, which have area, and
        which lie on the skin proper (worked out once: every posed check
        compares with them)."""
        if self._skin_triangles is None:
            tris = self.triangles[self.skin[self.triangles].all(axis=1)]
            n0 = normals(self.rest, tris)
            self._skin_triangles = (tris, n0, np.linalg.norm(n0, axis=1) > 1e-12 * self.iod ** 2,
                                    self.skin_proper[tris].all(axis=1))
        return self._skin_triangles

    def pose(self, preset):
        if preset not in self._posed:
            self._posed[preset] = self.rig.evaluate(self.rest, controls=self.presets[preset])
        return self._posed[preset]

    def moved(self, preset, name):
        """How the landmark's vertex moves in the preset, in the head frame
        (left, up, front), as % IOD; None when the landmark is missing."""
        mark = self.mark(name)
        if mark is None:
            return None
        v = mark["vertex"]
        d = self.pose(preset)[v] - self.rest[v]
        return 100.0 * np.array([d @ self.left, d @ self.up, d @ self.front]) / self.iod

    def local(self, points):
        q = points - self.nose
        return np.stack([q @ self.left, q @ self.up, q @ self.front], axis=-1)


class Result:
    def __init__(self, check, passed, value, detail):
        self.check, self.passed, self.value, self.detail = check, bool(passed), value, detail


def check_smile(h):
    moves = {s: h.moved("smile", "mouth_corner_" + s) for s in "LR"}
    # outwards: towards the subject's left for _L, right for _R
    worst = min(min(m[1], m[0] * (1 if s == "L" else -1)) for s, m in moves.items())
    return Result("smile", worst >= 3.0, worst,
                  "corner up/out (%% IOD) L %.1f/%.1f R %.1f/%.1f" % (
                      moves["L"][1], moves["L"][0], moves["R"][1], -moves["R"][0]))


def chin_vertex(h):
    """The front of the chin: the foremost midline skin vertex 0.10-0.14 W
    below the lower lip (where the jaw's weight is 1 on any face)."""
    q = h.local(h.rest)
    lip = h.local(h.point("lip_lower_center"))[1]
    band = h.skin & (np.abs(q[:, 0]) < 0.03 * h.width) & (q[:, 1] < lip - 0.10 * h.width) & \
        (q[:, 1] > lip - 0.14 * h.width)
    idx = np.nonzero(band)[0]
    return int(idx[np.argmax(q[idx, 2])]) if len(idx) else h.mark("lip_lower_center")["vertex"]


def check_mouth_open(h):
    jaw = h.rig.jaw
    v = chin_vertex(h)
    name = "chin"
    angle = np.radians(h.presets["mouth_open"].get("jaw", 0.0))
    axis = np.asarray(jaw["axis"], float)
    p = h.rest[v] - np.asarray(jaw["hinge_R"], float)
    # the rigid turn the jaw's angle asks for (Rodrigues)
    rigid = (p * np.cos(angle) + np.cross(axis, p) * np.sin(angle) + axis * (axis @ p) * (1 - np.cos(angle))) - p
    got = h.pose("mouth_open")[v] - h.rest[v]
    down = 100.0 * -(got @ h.up) / h.iod
    error = np.linalg.norm(got - rigid) / max(np.linalg.norm(rigid), 1e-12)
    return Result("mouth_open", down > 0 and error <= 0.10, down,
                  "%s down %.1f %% IOD, off the rigid turn by %.0f %%" % (name, down, 100 * error))


def check_surprise(h):
    rises = {n: h.moved("surprise", n) for n in ("brow_inner_L", "brow_inner_R", "brow_outer_L", "brow_outer_R")}
    found = {n: m[1] for n, m in rises.items() if m is not None}
    if not found:
        return Result("surprise", False, None, "no brow landmarks")
    worst = min(found.values())
    return Result("surprise", worst >= 1.0, worst, "brows up " + " ".join("%s %.1f" % (n[5:], u) for n, u in found.items()))


def check_anger(h):
    out = []
    for s in "LR":
        m = h.moved("anger", "brow_inner_" + s)
        if m is None:
            return Result("anger", False, None, "no inner brow landmarks")
        inward = -m[0] if s == "L" else m[0]
        out.append((s, -m[1], inward))
    worst = min(min(down, inward) for _, down, inward in out)
    return Result("anger", worst > 0.3, worst,
                  "inner brows down/in " + " ".join("%s %.1f/%.1f" % o for o in out))


def check_disgust(h):
    names = ("lip_upper_center", "nose_wing_L", "nose_wing_R")
    ups = {n: h.moved("disgust", n) for n in names}
    if any(u is None for u in ups.values()):
        return Result("disgust", False, None, "missing " + ", ".join(n for n, u in ups.items() if u is None))
    worst = min(u[1] for u in ups.values())
    return Result("disgust", worst > 0.5, worst, "up " + " ".join("%s %.1f" % (n, u[1]) for n, u in ups.items()))


def lid_gaps(h, posed):
    """Each eye with an opening: the largest gap between its rims at `posed`
    (% IOD) and how many lid vertices that started outside the eyeball end
    inside it; and notes on the eyes without one (lost: how many of those
    have a fitted eyeball part, so never blink)."""
    gaps, inside, notes, lost = [], 0, [], 0
    for side in "LR":
        lid = h.rig.eyelid(side)
        if len(lid["vertices"]) == 0:
            notes.append("%s: %s" % (side, lid["note"]))
            # an eyeball behind lids with no opening found: on every head
            # checked such an eye is open, and it would never blink
            if lid["centre_from"] == "eyeball part":
                lost += 1
                notes[-1] += " (but an eyeball part sits behind the lids: FAIL)"
            continue
        gaps.append(100.0 * h.rig.eyelid_gap(posed, side) / h.iod)
        centre, radius = np.asarray(lid["centre"], float), lid["radius"]
        v = lid["vertices"]
        # lid skin that started outside the eyeball must stay outside
        was_out = np.linalg.norm(h.rest[v] - centre, axis=1) > radius
        inside += int(np.sum(np.linalg.norm(posed[v][was_out] - centre, axis=1) < radius))
    return gaps, inside, notes, lost


def outermost_crossings(origin, directions, corners, chunk=64):
    """For each unit direction, how far out from `origin` the ray along it
    leaves the triangles (corners: T x 3 x 3) for the last time (Moller and
    Trumbore), nan where it crosses none."""
    a = corners[:, 0]
    e1, e2 = corners[:, 1] - a, corners[:, 2] - a
    s = origin - a
    q = np.cross(s, e1)
    out = np.full(len(directions), np.nan)
    for k in range(0, len(directions), chunk):
        d = directions[k:k + chunk, None, :]
        h = np.cross(d, e2)
        det = np.einsum("ntj,tj->nt", h, e1)
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.einsum("ntj,tj->nt", h, s) / det
            v = np.einsum("nj,tj->nt", directions[k:k + chunk], q) / det
            t = np.einsum("tj,tj->t", e2, q)[None, :] / det
        hit = (np.abs(det) > 1e-300) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
        far = np.where(hit, t, -np.inf).max(axis=1)
        out[k:k + chunk] = np.where(np.isfinite(far), far, np.nan)
    return out


def eyeball_showing(h, posed, side, eyes):
    """How far the eyeball shows through the closed lid at `posed`: the most
    the skin lies nearer the eye's centre than an eyeball vertex (`eyes`:
    eyeball_vertices), along the ray through it, over the eyeball's vertices
    in front that no skin covers at rest (seen through the opening), as a
    share of the eyeball's radius (0 when none shows through; rays that
    cross no skin at all pass between the rims, which the gap measures)."""
    lid = h.rig.eyelid(side)
    if lid["centre_from"] != "eyeball part" or len(lid["vertices"]) == 0:
        return 0.0
    centre, radius = np.asarray(lid["centre"], float), lid["radius"]
    d = h.rest[eyes] - centre
    d = d[(np.linalg.norm(d, axis=1) < 1.3 * radius) & (d @ h.front > 0)]
    if len(d) == 0:
        return 0.0
    r = np.linalg.norm(d, axis=1)
    u = d / r[:, None]
    tris = h.skin_triangles()[0]
    tris = tris[(np.linalg.norm(h.rest[tris] - centre, axis=2) < 3 * radius).any(axis=1)]
    seen = np.isnan(outermost_crossings(centre, u, h.rest[tris]))
    if not seen.any():
        return 0.0
    closed = outermost_crossings(centre, u[seen], posed[tris])
    return float(np.nanmax(np.append((r[seen] - closed) / radius, 0.0)))


def check_blink(h):
    posed = h.pose("blink")
    gaps, inside, notes, lost = lid_gaps(h, posed)
    if not gaps:
        return Result("blink", not lost, None, "; ".join(notes) or "no eyes")
    worst = max(gaps)
    eyes = eyeball_vertices(h)
    showing = max(eyeball_showing(h, posed, side, eyes) for side in "LR")
    return Result("blink", worst <= 1.0 and inside == 0 and showing <= 0.01 and not lost, worst,
                  "gap %s %% IOD, %d lid vertices inside the eyeball, the eyeball through the lid by %.3f R%s" % (
                      "/".join("%.2f" % g for g in gaps), inside, showing, ("; " + "; ".join(notes)) if notes else ""))


def far_vertices(h):
    """Back of the head, the ears and the neck: well behind the ear roots
    (or, without ears, the face's sides), the ears themselves (out past the
    root of the ear on the vertex's own side and not in front of it: the
    cheek and temple in front of the ear belong to the jaw and the frontalis,
    and an artist's jawOpen or browOuterUp moves them by 1-3 % IOD), or well
    below the chin: 0.7 W below the mouth corners. The jaw's lower border lies
    about 0.3 W below the mouth, but the throat under it stretches when the
    jaw opens: ICT's artist-made jawOpen moves it 5 % IOD at 0.45-0.5 W and
    under 0.1 % only from 0.75 W."""
    q = h.local(h.rest)
    chin = h.local(h.point("mouth_corner_L"))[1] - 0.70 * h.width
    ears = {s: h.local(h.point("ear_root_" + s)) for s in "LR" if h.mark("ear_root_" + s)}
    if len(ears) < 2:
        return h.skin & ((q[:, 2] < -0.55 * h.width) | (np.abs(q[:, 0]) > 0.5 * h.width) | (q[:, 1] < chin))
    back = min(e[2] for e in ears.values()) - 0.05 * h.width
    # +left is the subject's left: ear_root_L's side
    own = np.where(q[:, 0] > 0, ears["L"][0], -ears["R"][0])
    ear_front = np.where(q[:, 0] > 0, ears["L"][2], ears["R"][2]) + 0.02 * h.width
    on_ear = (np.abs(q[:, 0]) > own) & (q[:, 2] < ear_front)
    return h.skin & ((q[:, 2] < back) | on_ear | (q[:, 1] < chin))


def most_moved(h, mask):
    """The most any `mask` vertex moves in a preset (% IOD), and that preset."""
    worst, which = 0.0, ""
    for name in h.presets:
        m = 100.0 * np.linalg.norm(h.pose(name)[mask] - h.rest[mask], axis=1).max() / h.iod
        if m > worst:
            worst, which = m, name
    return worst, which


def check_still(h):
    far = far_vertices(h)
    if not far.any():
        return Result("still", True, 0.0, "no vertices far from the face")
    worst, which = most_moved(h, far)
    return Result("still", worst < 0.1, worst, "%d far vertices, most moved %.3f %% IOD (%s)" % (
        int(far.sum()), worst, which or "-"))


def eyeball_vertices(h):
    """The vertices of the separate parts that lie in an eye's fitted eyeball
    sphere: a third or more of their vertices inside it, half within 1.1 of
    its radius (the sclera, the iris and what bulges a little past the
    sphere; not lash cards or shells along the lid margins)."""
    out = np.zeros(len(h.rest), bool)
    for side in "LR":
        lid = h.rig.eyelid(side)
        if lid["centre_from"] != "eyeball part":
            continue
        r = np.linalg.norm(h.rest - np.asarray(lid["centre"], float), axis=1) / lid["radius"]
        for p in np.unique(h.part[~h.skin]):
            mine = h.part == p
            if np.mean(r[mine] < 1.0) >= 1 / 3 and np.median(r[mine]) <= 1.1:
                out |= mine
    return out


def check_eyes_still(h):
    eyes = eyeball_vertices(h)
    if not eyes.any():
        return Result("eyes_still", True, 0.0, "no eyeball parts")
    worst, which = most_moved(h, eyes)
    return Result("eyes_still", worst == 0.0, worst, "%d eyeball vertices, most moved %.3f %% IOD (%s)" % (
        int(eyes.sum()), worst, which or "-"))


def normals(points, triangles):
    return np.cross(points[triangles[:, 1]] - points[triangles[:, 0]], points[triangles[:, 2]] - points[triangles[:, 0]])


def turned_over(h, posed):
    """Skin triangles (with area at rest) that `posed` turns over: (all, on the skin proper)."""
    tris, n0, ok, proper = h.skin_triangles()
    over = (np.einsum("ij,ij->i", n0, normals(posed, tris)) <= 0) & ok
    return int(over.sum()), int((over & proper).sum())


def flip_result(check, h, posed):
    """The Result of `check`: no skin triangle turns over in any of the
    (name, positions) of `posed`."""
    flips = {}
    for name, positions in posed:
        count, proper = turned_over(h, positions)
        if count:
            flips[name] = (count, proper)
    return Result(check, not flips, sum(c for c, _ in flips.values()),
                  "flipped: " + ", ".join("%s %d (%d on the skin proper)" % (k, c, p) for k, (c, p) in flips.items())
                  if flips else "none")


def check_no_flip(h):
    return flip_result("no_flip", h, ((name, h.pose(name)) for name in h.presets))



def check_arkit_no_flip(h):
    """(--with-arkit, not one of the issue's checks) No skin triangle turns
    over in any ARKit shape (eyeWide opens the lids wider than modelled)."""
    with open(ARKIT) as f:
        shapes = {p["name"]: p["controls"] for p in native().parse_presets(f.read())}
    return flip_result("arkit_no_flip", h,
                       ((name, h.rig.evaluate(h.rest, controls=controls)) for name, controls in shapes.items()))


def check_blink_way(h):
    """(--with-blink-way, not one of the issue's checks) Nothing turns over
    on the way between open and closed (the add-on's blink keys lie at 1/4,
    1/2 and 3/4; Blender blends between them)."""
    flips = {}
    for amount in np.arange(1, 20) / 20:
        count, _ = turned_over(h, h.rig.evaluate(h.rest, blink_L=amount, blink_R=amount))
        if count:
            flips["%.2f" % amount] = count
    return Result("blink_way", not flips, max(flips.values(), default=0),
                  "flipped at " + ", ".join("%s: %d" % kv for kv in flips.items()) if flips else "none")


EXPRESSIONS = ("smile", "surprise", "anger", "fear", "sadness", "disgust", "confusion")


def check_blink_during(h):
    """(--with-blink, not one of the issue's checks) Each expression with a
    full blink on top: the lids still close (<= 1 % IOD) and nothing turns over."""
    bad, worst = [], 0.0
    for name in EXPRESSIONS:
        if name not in h.presets:
            continue
        controls = dict(h.presets[name], blink=1.0)
        posed = h.rig.evaluate(h.rest, controls=controls)
        gaps = lid_gaps(h, posed)[0]
        gap, (folds, _) = max(gaps or [0.0]), turned_over(h, posed)
        worst = max(worst, gap)
        if gap > 1.0 or folds:
            bad.append("%s gap %.2f %% IOD, %d folds" % (name, gap, folds))
    return Result("blink_during", not bad, worst, "; ".join(bad) or "every expression closes with a blink")


def mirror_partners(h, vertices, k=3):
    """For each given vertex, the k skin vertices nearest its mirror image,
    (n, k) (in chunks: a dense distance matrix of the whole head would not
    fit). Several: film heads lay shells and lashes right on the skin, so the
    vertex nearest a mirror image may belong to another piece."""
    skin_idx = np.nonzero(h.skin)[0]
    pts = h.rest[skin_idx]
    plane = h.nose @ h.left
    out = np.empty((len(vertices), k), int)
    for start in range(0, len(vertices), 512):
        chunk = h.rest[vertices[start:start + 512]]
        mirrored = chunk - 2.0 * ((chunk @ h.left) - plane)[:, None] * h.left
        d = ((mirrored[:, None, :] - pts[None, :, :]) ** 2).sum(-1)
        out[start:start + 512] = skin_idx[np.argpartition(d, k, axis=1)[:, :k]]
    return out


def check_symmetry(h):
    worst, which = 0.0, ""
    mirror = np.eye(3) - 2.0 * np.outer(h.left, h.left)
    for name in SYMMETRIC_PRESETS:
        d = h.pose(name) - h.rest
        moved = np.nonzero(h.skin_proper & (np.linalg.norm(d, axis=1) > 1e-4 * h.iod))[0]
        if not len(moved):
            continue
        partners = mirror_partners(h, moved)
        # The skin as modelled (ICT's occlusion shells welded onto its lids
        # are not symmetric meshes), only vertices that have a mirror vertex
        # (within 0.5 % IOD), and of those the partner that moves most like
        # the mirror image.
        image = h.rest[moved] @ mirror.T + 2.0 * (h.nose @ h.left) * h.left
        near = np.linalg.norm(h.rest[partners] - image[:, None, :], axis=2) < 0.005 * h.iod
        diff = np.linalg.norm(d[moved][:, None, :] - d[partners] @ mirror.T, axis=2)
        diff = np.where(near, diff, np.inf).min(axis=1)
        diff = diff[np.isfinite(diff)]
        if not len(diff):
            continue
        err = 100.0 * diff.max() / h.iod
        if err > worst:
            worst, which = err, name
    return Result("symmetry", worst <= 1.0, worst, "largest mirror difference %.2f %% IOD (%s)" % (worst, which or "-"))


CHECKS = (check_smile, check_mouth_open, check_surprise, check_anger, check_disgust, check_blink, check_still, check_eyes_still,
          check_no_flip)


def run_checks(head, symmetric=False, with_blink=False, with_arkit=False, with_blink_way=False):
    """Every check on one head: a list of Result."""
    extra = (((check_symmetry,) if symmetric else ()) + ((check_blink_during,) if with_blink else ()) +
             ((check_arkit_no_flip,) if with_arkit else ()) + ((check_blink_way,) if with_blink_way else ()))
    return [c(head) for c in CHECKS + extra]


def ict_heads(shared, seeds, out_dir):
    """Random ICT identities with painted textures (ict_sample.py), cached in out_dir."""
    paths = []
    for seed in seeds:
        path = os.path.join(out_dir, "ict_%d_0.obj" % seed)
        if not os.path.isfile(path):
            subprocess.run([sys.executable, os.path.join(shared, "tools", "ict_sample.py"), out_dir, "--seed",
                            str(seed), "--count", "1", "--texture"], check=True, stdout=subprocess.DEVNULL)
        paths.append(path)
    return paths


def seed_range(text):
    """'7000-7004' or '7000-7004,7100,7200-7203' -> the seeds, in order."""
    seeds = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        seeds += range(int(a), int(b or a) + 1)
    return seeds


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("heads", nargs="*", help="OBJ files")
    ap.add_argument("--ict-seeds", type=seed_range, default=[],
                    help="e.g. 7000-7004 or 7000-7004,7100-7107: random ICT identities")
    ap.add_argument("--shared", default=os.path.normpath(os.path.join(REPO, "..", "shared")))
    ap.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "facerig_rig_checks"))
    ap.add_argument("--presets", default=PRESETS)
    ap.add_argument("--symmetric", action="store_true", help="also check mirror symmetry (symmetric heads only)")
    ap.add_argument("--with-blink", action="store_true",
                    help="also pose every expression with a full blink on top (not one of the issue's checks)")
    ap.add_argument("--with-arkit", action="store_true",
                    help="also pose every ARKit shape of native/data/arkit.json (not one of the issue's checks)")
    ap.add_argument("--with-blink-way", action="store_true",
                    help="also blink both eyes by 0.05 to 0.95 (not one of the issue's checks)")
    ap.add_argument("--json", help="write the results here")
    ap.add_argument("--jitter", type=float, default=0.0,
                    help="first move every vertex by Gaussian noise of this share of the head's size "
                         "(bounding box diagonal; e.g. 0.0003), as a scan's noise")
    ap.add_argument("--seed", type=int, default=1, help="the jitter's random seed")
    args = ap.parse_args(argv)
    paths = list(args.heads)
    if args.ict_seeds:
        if not os.path.isdir(args.shared):
            print("rig_checks: %s not found (needed for --ict-seeds)" % args.shared, file=sys.stderr)
            return 2
        os.makedirs(args.work, exist_ok=True)
        paths += ict_heads(args.shared, args.ict_seeds, args.work)
    if not paths:
        ap.print_usage(sys.stderr)
        return 2
    failed, report = 0, []
    for path in paths:
        try:
            head = Head(path, args.presets, args.jitter, args.seed, arkit=args.with_arkit)
            name, results = head.name, run_checks(head, args.symmetric, args.with_blink, args.with_arkit, args.with_blink_way)
        except native().InputError as e:
            # a head the rig refuses is a failure of its own; the others still run
            name, results = os.path.basename(path), [Result("build", False, 0, "no rig: %s" % e)]
        for r in results:
            failed += not r.passed
            print("%-28s %-10s %-4s %s" % (name[:28], r.check, "ok" if r.passed else "FAIL", r.detail))
            report.append({"head": name, "check": r.check, "passed": r.passed, "value": r.value,
                           "detail": r.detail})
    print("rig_checks: %d of %d checks failed" % (failed, len(report)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
