#!/usr/bin/env python3
"""Picture of the landmark search on one head, for people tuning the detector.

Usage: plot_search.py MESH.obj OUT.png [--ref REF.json] [--view front|left|right] [--size 900]
                      [--shade fold|colour] [--only FEATURE ...]

An orthographic view in the detected head frame: every vertex coloured by its
histogram-equalised normal change rate (dark = flat, bright = folding fast)
or, with --shade colour, by the colour the texture stage gave it; then each
feature search's region (blue), candidates (yellow) and chosen cluster (red)
(only those named with --only, e.g. lips brow_L eye_R), the detected
landmarks (green) and, with --ref, the reference landmarks (white). Needs
numpy and the built module (build/python).
"""
import argparse
import json
import os
import struct
import sys
import zlib

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'build', 'python'))
import facerig_native  # noqa: E402


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b''.join(b'\x00' + rgb[y].tobytes() for y in range(h))

    def chunk(tag, data):
        return struct.pack('>I', len(data)) + tag + data + struct.pack('>I', zlib.crc32(tag + data) & 0xffffffff)
    with open(path, 'wb') as f:
        f.write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0))
                + chunk(b'IDAT', zlib.compress(raw, 6)) + chunk(b'IEND', b''))


def splat(img, depth, xy, z, colour, radius):
    """Draws discs at xy (pixels) where they are in front of what is there (z larger)."""
    h, w, _ = img.shape
    for (x, y), d in zip(xy.astype(int), z):
        x0, x1, y0, y1 = max(x - radius, 0), min(x + radius + 1, w), max(y - radius, 0), min(y + radius + 1, h)
        if x0 >= x1 or y0 >= y1:
            continue
        patch = depth[y0:y1, x0:x1]
        mask = patch <= d
        img[y0:y1, x0:x1][mask] = colour
        patch[mask] = d


def rasterize(px, z, T, colour, size):
    """Flat-shaded triangles (colour = mean of the corners) with a depth buffer."""
    img = np.zeros((size, size, 3), np.uint8)
    depth = np.full((size, size), -np.inf)
    for tri in T:
        p = px[tri]
        x0, y0 = np.floor(p.min(0)).astype(int)
        x1, y1 = np.ceil(p.max(0)).astype(int)
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, size - 1), min(y1, size - 1)
        if x0 > x1 or y0 > y1:
            continue
        gx, gy = np.meshgrid(np.arange(x0, x1 + 1) + 0.5, np.arange(y0, y1 + 1) + 0.5)
        (ax, ay), (bx, by), (cx, cy) = p
        den = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy)
        if abs(den) < 1e-12:
            continue
        l0 = ((by - cy) * (gx - cx) + (cx - bx) * (gy - cy)) / den
        l1 = ((cy - ay) * (gx - cx) + (ax - cx) * (gy - cy)) / den
        l2 = 1 - l0 - l1
        inside = (l0 >= 0) & (l1 >= 0) & (l2 >= 0)
        d = l0 * z[tri[0]] + l1 * z[tri[1]] + l2 * z[tri[2]]
        patch = depth[y0:y1 + 1, x0:x1 + 1]
        m = inside & (d > patch)
        patch[m] = d[m]
        img[y0:y1 + 1, x0:x1 + 1][m] = colour[tri].mean(0).astype(np.uint8)
    return img, depth


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('mesh')
    ap.add_argument('out')
    ap.add_argument('--ref')
    ap.add_argument('--view', default='front', choices=['front', 'left', 'right'])
    ap.add_argument('--size', type=int, default=900)
    ap.add_argument('--around', help='zoom on this landmark (from --ref, else detected)')
    ap.add_argument('--half', type=float, default=0.6, help='half the view width, in head widths')
    ap.add_argument('--shade', default='fold', choices=['fold', 'colour'])
    ap.add_argument('--only', nargs='*', help='draw only these searches')
    a = ap.parse_args()
    m = facerig_native.read_obj(a.mesh, load_images=True)
    V, T = m['vertices'], m['triangles']
    det = facerig_native.detect_landmarks(V, T, m.get('corner_uvs'), m['triangle_material'], m['images'],
                                          m.get('vertex_colors'), traces=True, colours=True)
    fields = facerig_native.surface_fields(V, T)
    f = det['frame']
    L, U, F, N = (np.array(f[k]) for k in ('left', 'up', 'front', 'nose_tip'))
    axes = {'front': (L, U, F), 'left': (-F, U, L), 'right': (F, U, -L)}[a.view]
    # Side views centre on the ear, about 0.6 head widths behind the nose tip.
    P = V - N + (0 if a.view == 'front' else 0.6 * f['width']) * F
    N = N - (0 if a.view == 'front' else 0.6 * f['width']) * F
    x, y, z = P @ axes[0], P @ axes[1], P @ axes[2]
    half = a.half * f['width']
    scale = a.size / (2 * half)
    cx, cy = 0.0, 0.1 * f['width']
    if a.around:
        src = json.load(open(a.ref))['landmarks'] if a.ref else det['landmarks']
        q = np.array(src[a.around]['xyz']) - N
        cx, cy = q @ axes[0], q @ axes[1]
    px = np.stack([(x - cx + half) * scale, (half - y + cy) * scale], 1)
    rate = fields['normal_rate']
    order = np.argsort(np.argsort(rate)) / max(len(rate) - 1, 1)
    shade = np.clip(np.abs(fields['normals'] @ axes[2]), 0.2, 1.0)
    colour = np.stack([order * 200 + 30] * 3, 1) * shade[:, None]
    if a.shade == 'colour':
        colour = det['vertex_rgb'] * 255 * shade[:, None]
    img, depth = rasterize(px, z, T, colour, a.size)
    eps = 1e-3 * f['width']
    for t in det['traces']:
        if a.only and t['feature'] not in a.only:
            continue
        for key, colour in (('region', (40, 60, 200)), ('candidates', (230, 210, 40)), ('chosen', (230, 40, 40))):
            idx = np.asarray(t[key], int)
            splat(img, depth, px[idx], z[idx] + eps, colour, 1)
    for name, p in det['landmarks'].items():
        if p:
            i = p['vertex']
            splat(img, depth, px[[i]], [np.inf], (40, 230, 60), 5)
    if a.ref:
        for name, p in json.load(open(a.ref))['landmarks'].items():
            if p:
                q = np.array(p['xyz']) - N
                qx = np.array([[(q @ axes[0] - cx + half) * scale, (half - q @ axes[1] + cy) * scale]])
                splat(img, depth, qx, [np.inf], (255, 255, 255), 3)
    write_png(a.out, img)
    print(a.out)


if __name__ == '__main__':
    main()
