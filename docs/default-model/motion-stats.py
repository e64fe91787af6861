#!/usr/bin/python3
"""Per-keypoint statistics of motion against ConductorMotion100's (issue 27's table), for data or generated motion.

Usage: motion-stats.py [--json OUT] PATH [PATH ...]
  PATH  a .npy motion (frames x 13 x 2, ConductorMotion100 coordinates) or a folder searched for motion.npy files
        (a split or root of `ictus synth-data`) or, failing that, for *.npy files (a folder of `ictus generate` outputs)
Prints, per keypoint group, the standard deviation of x and y pooled over every frame of every piece and within a
piece (each piece's own, averaged over pieces), each beside ConductorMotion100's pooled figure; each keypoint's mean
against ConductorMotion100's mean pose; how steady the bones are; and how much lies outside the image.
A group's figure is the mean of its keypoints' standard deviations (as the issue's table quotes them).
ConductorMotion100's statistics: Chen et al. 2021 (VirtualConductor), the dataset's per-keypoint mean and spread.
numpy only; a reading aid, not part of Ictus.
"""
import json
import os
import sys

import numpy as np

# ConductorMotion100 (Chen et al. 2021): mean pose (x, y per keypoint 0..12) and per-keypoint standard deviation.
CM100_MEAN = np.array([(0.506, 0.409), (0.527, 0.387), (0.487, 0.385), (0.554, 0.383), (0.452, 0.378),
                       (0.601, 0.479), (0.399, 0.483), (0.652, 0.596), (0.344, 0.612), (0.625, 0.603),
                       (0.344, 0.632), (0.563, 0.751), (0.437, 0.750)])
GROUPS = [("head (0-4)", [0, 1, 2, 3, 4], (0.077, 0.058)), ("shoulders (5, 6)", [5, 6], (0.057, 0.034)),
          ("elbows (7, 8)", [7, 8], (0.064, 0.062)), ("left wrist (9)", [9], (0.111, 0.135)),
          ("right wrist (10)", [10], (0.098, 0.112)), ("hips (11, 12)", [11, 12], (0.042, 0.010))]
LIMBS = [(0, 1), (0, 2), (1, 3), (2, 4), (5, 6), (5, 7), (7, 9), (6, 8), (8, 10), (11, 12), (5, 11), (6, 12)]


def find(paths):
    files = []
    for p in paths:
        if os.path.isdir(p):
            found = [os.path.join(d, "motion.npy") for d, _, names in os.walk(p) if "motion.npy" in names]
            if not found:
                found = [os.path.join(d, n) for d, _, names in os.walk(p) for n in names if n.endswith(".npy")]
            files += sorted(found)
        else:
            files.append(p)
    return files


def stats(motions):
    pooled = np.concatenate(motions)
    out = {"pieces": len(motions), "frames": int(len(pooled)), "groups": []}
    for name, joints, ref in GROUPS:
        row = {"name": name, "cm100": ref}
        row["pooled"] = [float(pooled[:, joints, c].std(axis=0).mean()) for c in (0, 1)]
        row["within"] = [float(np.mean([m[:, joints, c].std(axis=0).mean() for m in motions])) for c in (0, 1)]
        row["within_min"] = [float(np.min([m[:, joints, c].std(axis=0).mean() for m in motions])) for c in (0, 1)]
        row["ratio"] = [row["pooled"][c] / ref[c] for c in (0, 1)]
        out["groups"].append(row)
    mean = pooled.mean(axis=0)
    out["mean"] = mean.tolist()
    out["mean_off"] = np.linalg.norm(mean - CM100_MEAN, axis=1).tolist()  # distance per keypoint
    out["mean_off_max_coord"] = float(np.abs(mean - CM100_MEAN).max())
    change, cv = [], []
    for m in motions:
        lengths = np.stack([np.linalg.norm(m[:, a] - m[:, b], axis=1) for a, b in LIMBS], axis=1)
        change.append(np.abs(lengths / lengths.mean(axis=0) - 1).ravel())
        cv.append(lengths.std(axis=0) / lengths.mean(axis=0))
    cv = np.stack(cv)
    out["bone_change_median"] = float(np.median(np.concatenate(change)))
    out["bone_cv_max"] = float(cv.mean(axis=0).max())  # the least steady bone's mean coefficient of variation
    out["bone_cv"] = cv.mean(axis=0).tolist()
    out["outside"] = float(np.mean((pooled < 0) | (pooled > 1)))
    tilt = [np.degrees(np.arctan2(m[:, 5, 1] - m[:, 6, 1], m[:, 5, 0] - m[:, 6, 0])) for m in motions]
    out["shoulder_tilt_within_deg"] = float(np.mean([t.std() for t in tilt]))  # the shoulder line's roll in a piece
    out["speed_right_wrist"] = float(np.mean([np.linalg.norm(np.diff(m[:, 10], axis=0), axis=1).mean() for m in motions]))
    return out


def show(s):
    print(f"{s['pieces']} pieces, {s['frames']} frames ({s['frames'] / 30 / 3600:.2f} h)")
    print(f"{'std x / y':<18} {'CM100 pooled':>14} {'pooled':>14} {'ratio':>12} {'within a piece':>15} {'least piece':>13}")
    for g in s["groups"]:
        print(f"{g['name']:<18} {g['cm100'][0]:6.3f} / {g['cm100'][1]:.3f} {g['pooled'][0]:6.3f} / {g['pooled'][1]:.3f}"
              f" {g['ratio'][0]:5.2f} / {g['ratio'][1]:.2f} {g['within'][0]:7.3f} / {g['within'][1]:.3f}"
              f" {g['within_min'][0]:6.3f} / {g['within_min'][1]:.3f}")
    off = np.array(s["mean_off"])
    print("mean pose, distance from CM100's per keypoint:", " ".join(f"{v:.3f}" for v in off),
          f"(largest coordinate off {s['mean_off_max_coord']:.3f})")
    print(f"bones: median change {100 * s['bone_change_median']:.2f} %, largest coefficient of variation "
          f"{s['bone_cv_max']:.4f}; outside the image {100 * s['outside']:.3f} % of coordinates; "
          f"right wrist speed {s['speed_right_wrist']:.4f} per frame")
    print(f"shoulder line's tilt within a piece: standard deviation {s['shoulder_tilt_within_deg']:.1f} degrees")


def main(argv):
    out = None
    if len(argv) > 2 and argv[1] == "--json":
        out, argv = argv[2], argv[:1] + argv[3:]
    files = find(argv[1:])
    if not files:
        sys.exit("usage: motion-stats.py [--json OUT] PATH [PATH ...]  (no motion found)")
    motions = [np.load(f).astype(np.float64).reshape(-1, 13, 2) for f in files]
    s = stats(motions)
    show(s)
    if out:
        with open(out, "w") as f:
            json.dump(s, f, indent=1)


if __name__ == "__main__":
    main(sys.argv)
