#!/usr/bin/python3
"""Side-by-side SVG of motions' wrist, head and hip paths over a stretch of time, in ConductorMotion100's coordinates.

Usage: wrist-paths.py OUT.svg START_S SECONDS LABEL=motion.npy [LABEL=motion.npy ...]
Each panel shows one motion (frames x 13 x 2, 30 fps): the right wrist (red), the left wrist (blue), the nose and the
hip centre (grey), over [START_S, START_S + SECONDS), on the same unit square, with ConductorMotion100's mean pose
(Chen et al. 2021) as a faint skeleton for scale. numpy only; a reading aid, not part of Ictus.
"""
import importlib.util
import os
import sys

import numpy as np

# ConductorMotion100's mean pose, as motion-stats.py (beside this file) holds it.
_spec = importlib.util.spec_from_file_location("motion_stats", os.path.join(os.path.dirname(os.path.abspath(__file__)), "motion-stats.py"))
_stats = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_stats)
CM100_MEAN = _stats.CM100_MEAN
BONES = [(5, 6), (5, 7), (7, 9), (6, 8), (8, 10), (11, 12), (5, 11), (6, 12), (0, 1), (0, 2), (1, 3), (2, 4)]
SIZE, PAD, TOP = 420, 10, 30


def poly(points, ox, colour, width):
    d = " ".join(f"{ox + x * SIZE:.1f},{TOP + y * SIZE:.1f}" for x, y in points)
    return f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-linejoin="round"/>'


def panel(label, m, ox):
    out = [f'<rect x="{ox}" y="{TOP}" width="{SIZE}" height="{SIZE}" fill="white" stroke="#bbb"/>',
           f'<text x="{ox + 6}" y="{TOP - 10}" font-family="sans-serif" font-size="14">{label}</text>']
    for a, b in BONES:
        out.append(poly([CM100_MEAN[a], CM100_MEAN[b]], ox, "#e4e4e4", 3))
    hips = (m[:, 11] + m[:, 12]) / 2
    out += [poly(hips, ox, "#888", 1.5), poly(m[:, 0], ox, "#888", 1.5),
            poly(m[:, 9], ox, "#2060d0", 1.2), poly(m[:, 10], ox, "#d02020", 1.2)]
    return out


def main(argv):
    if len(argv) < 5:
        sys.exit(__doc__)
    out, start, seconds = argv[1], float(argv[2]), float(argv[3])
    panels = [a.split("=", 1) for a in argv[4:]]
    body = []
    for i, (label, path) in enumerate(panels):
        m = np.load(path).reshape(-1, 13, 2)[int(start * 30):int((start + seconds) * 30)]
        body += panel(label, m, PAD + i * (SIZE + PAD))
    width, height = PAD + len(panels) * (SIZE + PAD), TOP + SIZE + 24
    legend = (f'<text x="{PAD}" y="{height - 6}" font-family="sans-serif" font-size="12">right wrist (red), left wrist '
              f'(blue), nose and hip centre (grey), {seconds:g} s from {start:g} s; faint: ConductorMotion100\'s mean pose</text>')
    with open(out, "w") as f:
        f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">'
                f'<rect width="100%" height="100%" fill="#fafafa"/>{"".join(body)}{legend}</svg>\n')


if __name__ == "__main__":
    main(sys.argv)
