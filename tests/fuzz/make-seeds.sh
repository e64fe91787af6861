#!/usr/bin/env bash
# Writes tests/fuzz/corpus: the seeds MakeSeeds.cpp makes with Ictus's writers (needs build/sanitize's
# fuzz_make_seeds), the test fixtures that are small, hand-written beat lists, and audio made by ffmpeg.
set -euo pipefail
cd "$(dirname "$0")"
corpus=corpus
"${1:-../../build/sanitize/tests/fuzz/fuzz_make_seeds}" "$corpus"
cp ../data/fixtures/savgol_coeffs_11_3.npy ../beats/fixtures/beats_steady128_tempo.npy "$corpus/npy/"
mkdir -p "$corpus/beat_file" "$corpus/audio"
printf '0.5 1\n1.0 2\n1.5 3\n2.0 1\n' > "$corpus/beat_file/positions.txt"
printf '# a click track\n0.25\n0.75\n1.25\n' > "$corpus/beat_file/times.txt"
printf '0.500000\t0.500000\t1\n1.000000\t1.000000\t2\n1.500000\t1.500000\t1\n' > "$corpus/beat_file/audacity-labels.txt"
printf '0.5,1\n1.0,2\n\n1.5,1\n' > "$corpus/beat_file/commas.txt"
tone=(-f lavfi -i "sine=frequency=440:sample_rate=8000:duration=0.05")
ffmpeg -v error -y "${tone[@]}" -c:a pcm_s16le "$corpus/audio/tone.wav"
ffmpeg -v error -y "${tone[@]}" -ac 2 -c:a pcm_f32le "$corpus/audio/tone-stereo-float.wav"
ffmpeg -v error -y "${tone[@]}" -c:a flac "$corpus/audio/tone.flac"
ffmpeg -v error -y "${tone[@]}" -c:a libvorbis "$corpus/audio/tone.ogg"
ffmpeg -v error -y "${tone[@]}" -c:a libmp3lame -b:a 32k "$corpus/audio/tone.mp3"
/usr/bin/python3 make-regressions.py   # minimal cases of what the fuzzers found (regression-*)
ls -l "$corpus"/*/ | awk 'NF > 5 { n++; s += $5 } END { print n " seed files, " s " bytes" }'
