#!/usr/bin/python3
"""How rigid a model's raw arms are, and what holding them costs: session 35's bone-loss experiment.

Usage: bone-cv.py NAME=DIR [NAME=DIR ...]   each DIR a folder of `ictus generate --no-smooth --no-hold-limbs` outputs
For each folder: the four arm bones' coefficient of variation after the presentation's smoothing (Savitzky-Golay 19/5,
as the engine), the share of frames where a forearm is under half its mean length, and the frames where holding the
limbs at their mean lengths (as `generate` presents them) makes a wrist move more than 6 m/s and twice as fast as the
smoothed motion's wrist (a "whip": metres at ConductorMotion100's scale, 1 unit = 2 m). numpy only; a reading aid.
"""
import glob
import os
import sys

import numpy as np

ARMS = [(5, 7), (7, 9), (6, 8), (8, 10)]  # left upper arm, left forearm, right upper arm, right forearm
HELD = ARMS + [(0, 1), (1, 3), (0, 2), (2, 4)]


def savgol(x, window=19, order=5):
    half = window // 2
    u = np.arange(-half, half + 1) / half
    v = np.vander(u, order + 1, increasing=True)
    p = v @ np.linalg.solve(v.T @ v, v.T)
    out = np.empty_like(x)
    for i in range(half, len(x) - half):
        out[i] = np.tensordot(p[half], x[i - half:i + half + 1], axes=(0, 0))
    for i in range(half):
        out[i] = np.tensordot(p[i], x[:window], axes=(0, 0))
        out[len(x) - half + i] = np.tensordot(p[window - half + i], x[len(x) - window:], axes=(0, 0))
    return out


def lengths(m, limbs):
    return np.stack([np.linalg.norm(m[:, c] - m[:, p], axis=1) for p, c in limbs], 1)


def hold(m):
    out = m.copy()
    mean = lengths(m, HELD).mean(0)
    for b, (p, c) in enumerate(HELD):
        d = m[:, c] - m[:, p]
        length = np.linalg.norm(d, axis=1)
        out[:, c] = out[:, p] + (mean[b] / np.maximum(length, 1e-12))[:, None] * d
    return out


def whips(held, smooth):
    n = 0
    for j in (9, 10):
        vh = np.linalg.norm(np.diff(held[:, j], axis=0), axis=1) * 60
        vs = np.linalg.norm(np.diff(smooth[:, j], axis=0), axis=1) * 60
        n += int(((vh > 6) & (vh > 2 * vs)).sum())
    return n


print(f"{'model':<12} {'pieces':>6} {'CV L upper / fore, R upper / fore':>36} {'forearm < half':>15} {'whips/min':>10}")
for arg in sys.argv[1:]:
    name, folder = arg.split("=", 1)
    cv, short, whip, minutes = [], [], 0, 0.0
    for f in sorted(glob.glob(os.path.join(folder, "*.npy"))):
        m = savgol(np.load(f).reshape(-1, 13, 2).astype(np.float64))
        arm = lengths(m, ARMS)
        cv.append(arm.std(0) / arm.mean(0))
        short.append((arm[:, [1, 3]] / arm[:, [1, 3]].mean(0) < 0.5).mean())
        whip += whips(hold(m), m)
        minutes += len(m) / 30 / 60
    c = np.mean(cv, 0)
    print(f"{name:<12} {len(cv):>6} {c[0]:8.3f} / {c[1]:.3f}, {c[2]:.3f} / {c[3]:.3f}      {100 * np.mean(short):6.1f} %"
          f" {whip / minutes:10.1f}")
