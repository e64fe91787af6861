#!/usr/bin/env bash
# A strip of video frames for each of several models conducting the same recording, one row per model (the model
# card's picture): 6 frames 0.2 s apart from START seconds, as `ictus generate --mp4` renders them.
# Usage: docs/default-model/frame-strip.sh AUDIO START OUT.png LABEL=MODEL [LABEL=MODEL ...]
set -euo pipefail
cd "$(dirname "$0")/../.."
audio=$1 start=$2 out=$3
shift 3
ictus=${ICTUS:-./build/trainer/ictus}
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rows=()
for pair in "$@"; do
  label=${pair%%=*} model=${pair#*=}
  $ictus generate --audio "$audio" --model "$model" --out "$work/$label" --duration 60 --seed 1 --mp4 > /dev/null
  video=$(find "$work/$label" -name '*.mp4' | head -1)
  ffmpeg -loglevel error -y -ss "$start" -i "$video" -frames:v 1 \
    -vf "fps=5,crop=600:600:340:60,scale=240:240,tile=6x1,drawtext=fontfile=$font:text='$label':x=8:y=8:fontsize=18:fontcolor=black" \
    "$work/$label.png"
  rows+=(-i "$work/$label.png")
done
if [ $(( ${#rows[@]} / 2 )) -gt 1 ]; then
  ffmpeg -loglevel error -y "${rows[@]}" -filter_complex "vstack=inputs=$(( ${#rows[@]} / 2 ))" "$out"
else
  cp "$work/${1%%=*}.png" "$out"
fi
echo "wrote $out"
