#!/usr/bin/env bash
# Issue 28's label-free check of a beat finder on real recordings: the beats `ictus beats` finds in the first 60 s of
# each recording against those it finds in the same music time-stretched (0.8, 0.9, 1.1, 1.25; FFmpeg's rubberband
# filter, beats mapped back), with room echoes, with white noise at 20 dB SNR, with an EQ tilt, and as Opus and MP3
# at 64 kbit/s; then consistency.py's F-measures (+-70 ms) per recording and variant, and the metrical-level switches.
# Usage: docs/beats/consistency.sh MODEL OUT [TRACK ...]   (default: the 31 wesnoth-1.16-music tracks of
# docs/default-model/real-recordings.sh; apt-get install wesnoth-1.16-music first)
set -euo pipefail
cd "$(dirname "$0")/../.."
model=$1 out=$2
shift 2
ictus=${ICTUS:-./build/trainer/ictus}
music=/usr/share/games/wesnoth/1.16/data/core/music
tracks=("$@")
if [ ${#tracks[@]} -eq 0 ]; then
  tracks=($(sed -n '/^tracks=(/,/)/p' docs/default-model/real-recordings.sh | tr -d '()' | sed 's/tracks=//'))
fi
mkdir -p "$out"
for t in "${tracks[@]}"; do
  d="$out/$t"
  mkdir -p "$d"
  src="$music/$t.ogg"
  [ -f "$src" ] || { echo "error: $src is missing" >&2; exit 1; }
  ff() { ffmpeg -loglevel error -y -t 60 -i "$src" "$@"; }
  [ -f "$d/original.wav" ] || ff -ac 1 -ar 44100 "$d/original.wav"
  for r in 0.8 0.9 1.1 1.25; do
    [ -f "$d/stretch$r.wav" ] || ff -af "rubberband=tempo=$r" -ac 1 -ar 44100 "$d/stretch$r.wav"
  done
  [ -f "$d/echo.wav" ] || ff -af "aecho=0.8:0.75:43|89|167|311:0.45|0.35|0.25|0.15" -ac 1 -ar 44100 "$d/echo.wav"
  [ -f "$d/tilt.wav" ] || ff -af "bass=g=8:f=200,treble=g=-8:f=3000" -ac 1 -ar 44100 "$d/tilt.wav"
  [ -f "$d/noise.wav" ] || /usr/bin/python3 docs/beats/consistency.py --add-noise 20 "$d/original.wav" "$d/noise.wav"
  [ -f "$d/opus64.ogg" ] || ff -ac 2 -c:a libopus -b:a 64k "$d/opus64.ogg"
  [ -f "$d/mp3_64.mp3" ] || ff -ac 2 -c:a libmp3lame -b:a 64k "$d/mp3_64.mp3"
  for f in "$d"/original.wav "$d"/stretch*.wav "$d"/echo.wav "$d"/tilt.wav "$d"/noise.wav "$d"/opus64.ogg "$d"/mp3_64.mp3; do
    $ictus beats --audio "$f" --model "$model" --out "$d/beats" > /dev/null
  done
  echo "$t" >&2
done
/usr/bin/python3 docs/beats/consistency.py "$out" "${tracks[@]}"
