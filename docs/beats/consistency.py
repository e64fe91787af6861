#!/usr/bin/python3
"""Issue 28's label-free consistency of a beat finder: beats found on altered copies of a recording against those found
on the original, as F-measures (mir_eval's definition: +-70 ms, one-to-one, beats before 5 s ignored).

Usage: consistency.py [--beats SUBDIR] OUT TRACK [TRACK ...]   (after consistency.sh has written OUT/TRACK/beats/*.beats.txt;
                                     SUBDIR: read OUT/TRACK/SUBDIR/ instead, as bench/beats/beat_sweep decode writes)
       consistency.py --add-noise SNR_DB IN.wav OUT.wav  (white noise at that SNR, seeded; 16-bit PCM)
Prints one row per track (F per variant; for the 0.8 and 1.25 stretches F when either tempo octave counts) and the
mean and share >= 0.9 per variant; then the metrical-level switches of the originals: an 8 s stretch whose median
beat period is 1.5 times the piece's or more (or 1/1.5 or less). numpy only; a reading aid, not part of Ictus.
"""
import os
import sys
import wave

import numpy as np

STRETCH = {"stretch0.8": 0.8, "stretch0.9": 0.9, "stretch1.1": 1.1, "stretch1.25": 1.25}
VARIANTS = ["stretch0.9", "stretch1.1", "stretch0.8", "stretch1.25", "echo", "noise", "tilt", "opus64", "mp3_64"]
EITHER_OCTAVE = {"stretch0.8", "stretch1.25"}


def add_noise(snr_db, src, dst):
    with wave.open(src) as w:
        params, frames = w.getparams(), w.readframes(w.getnframes())
    x = np.frombuffer(frames, dtype=np.int16).astype(np.float64)
    rms = np.sqrt(np.mean(x ** 2))
    y = x + np.random.default_rng(28).normal(0.0, rms / 10 ** (snr_db / 20), x.shape)
    with wave.open(dst, "wb") as w:
        w.setparams(params)
        w.writeframes(np.clip(y, -32768, 32767).astype(np.int16).tobytes())


def read_beats(path):
    times = []
    for line in open(path):
        line = line.strip()
        if line and not line.startswith("#"):
            times.append(float(line.split()[0]))
    return np.array(times)


def f_measure(ref, est, window=0.07, skip=5.0):
    ref, est = ref[ref >= skip], est[est >= skip]
    if len(ref) == 0 or len(est) == 0:
        return 0.0
    i = j = hits = 0
    while i < len(ref) and j < len(est):  # greedy in time order: the largest one-to-one matching of events on a line
        if abs(ref[i] - est[j]) <= window:
            hits, i, j = hits + 1, i + 1, j + 1
        elif est[j] < ref[i]:
            j += 1
        else:
            i += 1
    p, r = hits / len(est), hits / len(ref)
    return 0.0 if hits == 0 else 2 * p * r / (p + r)


def octaves(ref):
    double = np.sort(np.concatenate([ref, (ref[:-1] + ref[1:]) / 2]))
    return [ref, double, ref[0::2], ref[1::2]]


def switches(beats, span=8.0, ratio=1.5):
    ibi = np.diff(beats)
    if len(ibi) < 4:
        return 0.0
    median = np.median(ibi)
    longest, start = 0.0, None
    for k in range(len(ibi)):
        window = ibi[(beats[:-1] >= beats[k] - span / 2) & (beats[:-1] < beats[k] + span / 2)]
        off = np.median(window) >= ratio * median or np.median(window) <= median / ratio
        if off and start is None:
            start = beats[k]
        if (not off or k == len(ibi) - 1) and start is not None:
            longest, start = max(longest, beats[k] - start), None
    return longest


def main(argv):
    if argv[:1] == ["--add-noise"]:
        add_noise(float(argv[1]), argv[2], argv[3])
        return
    subdir = "beats"
    if argv[:1] == ["--beats"]:
        subdir, argv = argv[1], argv[2:]
    out, tracks = argv[0], argv[1:]
    print("track\t" + "\t".join(VARIANTS))
    table = []
    switched = []
    for t in tracks:
        folder = os.path.join(out, t, subdir)
        original = read_beats(os.path.join(folder, "original.beats.txt"))
        row = []
        for v in VARIANTS:
            est = read_beats(os.path.join(folder, v + ".beats.txt")) * STRETCH.get(v, 1.0)
            refs = octaves(original) if v in EITHER_OCTAVE else [original]
            row.append(max(f_measure(r, est) for r in refs))
        table.append(row)
        switched.append((t, switches(original)))
        print(t + "\t" + "\t".join(f"{f:.3f}" for f in row))
    table = np.array(table)
    print("mean\t" + "\t".join(f"{f:.3f}" for f in table.mean(axis=0)))
    print(">= 0.9\t" + "\t".join(f"{int((c >= 0.9).sum())}/{len(tracks)}" for c in table.T))
    bad = [(t, s) for t, s in switched if s >= 8.0]
    print(f"metrical-level switches lasting >= 8 s in the originals: {len(bad)} of {len(tracks)}"
          + "".join(f"; {t} {s:.0f} s" for t, s in bad))


if __name__ == "__main__":
    main(sys.argv[1:])
