#!/usr/bin/python3
"""Beats found on a synthetic split against the generator's exact beats (truth.json): F-measure, CMLt and AMLt as
mir_eval 0.7 defines them (F: +-70 ms, one to one; CMLt / AMLt: continuity with 17.5 % phase and period tolerance,
AMLt also at double tempo, half tempo and off-beat; beats before 5 s ignored).

Usage: truth-scores.py SPLIT SUBDIR [SUBDIR ...]
  SPLIT   a split of `ictus synth-data --audio` (folders N/ with truth.json)
  SUBDIR  N/SUBDIR/audio.beats.txt, as bench/beats/beat_sweep decode writes them
Prints the means over clips per SUBDIR. numpy only; a reading aid, not part of Ictus.
"""
import json
import os
import sys

import numpy as np

from consistency import f_measure, read_beats  # the same F-measure (and beat files) as the consistency check


def variations(ref):
    double = np.interp(np.arange(0, len(ref) - 0.5, 0.5), np.arange(len(ref)), ref)
    return [ref, double[1::2], double, ref[0::2], ref[1::2]]


def total_accuracy(ref, est, phase_tol=0.175, period_tol=0.175):
    """mir_eval.beat.continuity's total accuracy for one reference variation."""
    n = max(len(ref), len(est))
    used = np.zeros(len(ref), bool)
    hits = 0
    for m in range(len(est)):
        d = np.abs(est[m] - ref)
        k = int(np.argmin(d))
        if used[k]:
            continue
        if m == 0 or k == 0:
            ref_iv = ref[k + 1] - ref[k] if k + 1 < len(ref) else ref[k] - ref[k - 1]
            est_iv = est[m + 1] - est[m] if m + 1 < len(est) else est[m] - est[m - 1]
        else:
            ref_iv, est_iv = ref[k] - ref[k - 1], est[m] - est[m - 1]
        if ref_iv > 0 and d[k] / ref_iv < phase_tol and abs(1 - est_iv / ref_iv) < period_tol:
            used[k] = True
            hits += 1
    return hits / n


def scores(ref, est):
    ref, est = ref[ref >= 5.0], est[est >= 5.0]
    if len(ref) < 2 or len(est) < 2:
        return 0.0, 0.0, 0.0
    totals = [total_accuracy(r, est) for r in variations(ref) if len(r) >= 2]
    return f_measure(ref, est, skip=5.0), totals[0], max(totals)


def main(argv):
    split, subdirs = argv[0], argv[1:]
    clips = sorted(d for d in os.listdir(split) if os.path.isfile(os.path.join(split, d, "truth.json")))
    print(f"{len(clips)} clips of {split}")
    print("beats\tF\tCMLt\tAMLt")
    for sub in subdirs:
        rows = []
        for c in clips:
            ref = np.array(json.load(open(os.path.join(split, c, "truth.json")))["beats"])
            rows.append(scores(ref, read_beats(os.path.join(split, c, sub, "audio.beats.txt"))))
        m = np.mean(rows, axis=0)
        print(f"{sub}\t{m[0]:.3f}\t{m[1]:.3f}\t{m[2]:.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
