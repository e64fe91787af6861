#!/usr/bin/python3
"""Per 6 s window style statistics of generated motion against the ground truth (the model card's session 16 table).

Usage: window-style.py DATA_SPLIT GENERATED N
  DATA_SPLIT  a split folder of `ictus synth-data --audio` (<k>/motion.npy, <k>/audio.wav)
  GENERATED   a folder with <k>/audio.npy from `ictus generate --audio DATA_SPLIT/<k>/audio.wav --out GENERATED/<k>`,
              or with <k>.npy: one system's folder of `ictus evaluate --motions DIR` (DATA_SPLIT is then its test split)
  N           the first N clips (those with a generated motion)
For each statistic: the mean over all windows, the spread of the clips' means (between pieces) and the root mean
spread across one clip's windows (within a piece). numpy only; a reading aid, not part of Ictus.
"""
import os
import sys

import numpy as np

WINDOW = 180  # frames (6 s at 30 fps), the bundled model's trained window
NAMES = ["right wrist s.d. x", "right wrist s.d. y", "right wrist mean y", "right wrist mean x", "right wrist speed",
         "left wrist s.d. x", "left wrist s.d. y", "left wrist mean y", "left wrist speed", "nose s.d. y"]


def speed(p):
    return np.linalg.norm(np.diff(p, axis=0), axis=1).mean()


def window_stats(m):
    rows = []
    for s in range(0, len(m) - WINDOW + 1, WINDOW):
        w = m[s:s + WINDOW]
        rw, lw, nose = w[:, 10], w[:, 9], w[:, 0]
        rows.append([rw[:, 0].std(), rw[:, 1].std(), rw[:, 1].mean(), rw[:, 0].mean(), speed(rw),
                     lw[:, 0].std(), lw[:, 1].std(), lw[:, 1].mean(), speed(lw), nose[:, 1].std()])
    return np.array(rows)


def summary(paths):
    s = np.array([window_stats(np.load(p)) for p in paths])  # clips, windows, statistics
    return s.mean(axis=(0, 1)), s.mean(axis=1).std(axis=0), np.sqrt(s.var(axis=1).mean(axis=0))


def main():
    data, generated, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    def motion(k):
        path = os.path.join(generated, k, "audio.npy")
        return path if os.path.exists(path) else os.path.join(generated, k + ".npy")
    clips = [str(k) for k in range(n) if os.path.exists(motion(str(k)))]
    truth = summary([os.path.join(data, k, "motion.npy") for k in clips])
    gen = summary([motion(k) for k in clips])
    print(f"{len(clips)} clips; ground truth / generated")
    print(f"{'statistic':20s} {'mean':>17s} {'between pieces':>17s} {'within a piece':>17s}")
    for i, name in enumerate(NAMES):
        cells = " ".join(f"{truth[j][i]:8.4f}/{gen[j][i]:<8.4f}" for j in range(3))
        print(f"{name:20s} {cells}")


if __name__ == "__main__":
    main()
