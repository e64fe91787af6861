#!/usr/bin/env bash
# Reproduces the bundled default model (resources/models/default.ictus) from nothing but this repository:
# synthetic data -> contrastive stage -> diffusion stage -> evaluation under the corrected protocol.
# Usage: scripts/train-default-model.sh [work-dir]   (sizes below; see resources/models/README.md for the figures)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/ictus-default-model}
ictus=${ICTUS:-./build/trainer/ictus}
HOURS=${HOURS:-1}
SEED=${SEED:-2026}
CONTRASTIVE_STEPS=${CONTRASTIVE_STEPS:-40}
DIFFUSION_STEPS=${DIFFUSION_STEPS:-400}
mkdir -p "$work"

[ -d "$work/data/train" ] || $ictus synth-data --out "$work/data" --hours "$HOURS" --seed "$SEED" --audio
[ -f "$work/m2snet.ictus" ] || $ictus train-contrastive --data "$work/data" --out "$work/m2snet.ictus" \
  --steps "$CONTRASTIVE_STEPS" --batch 4 --window 6 --clip-seconds 2 --seed "$SEED" --shuffle --val-every 20 --log-every 5
# A second, independent ST-GCN for the evaluation's features (never used in the model's own loss).
[ -f "$work/features.ictus" ] || $ictus train-contrastive --data "$work/data" --out "$work/features.ictus" \
  --steps "$CONTRASTIVE_STEPS" --batch 4 --window 6 --clip-seconds 2 --seed $((SEED + 1)) --shuffle --val-every 20 --log-every 5
$ictus train-diffusion --data "$work/data" --music-encoder "$work/m2snet.ictus" --out "$work/default.ictus" --resume \
  --steps "$DIFFUSION_STEPS" --layers 4 --positions 120 --window 4 --batch 8 --lr 5e-4 --ema 0.99 \
  --w-feat 0 --seed "$SEED" --checkpoint-every 50 --val-every 100 --log-every 5
$ictus evaluate --data "$work/data" --split test --model "$work/default.ictus" --features "$work/features.ictus" \
  --steps 20 --json "$work/eval.json" --report "$work/report.html" --log "$work/default.ictus.log.jsonl"
# The bundled example piece: 45 s of a test-split folder's rendered music (never trained on), as Ogg Vorbis.
[ -f "$work/example.ogg" ] || ffmpeg -loglevel error -y -i "$work/data/test/0/audio.wav" -t 45 -c:a libvorbis -q:a 4 "$work/example.ogg"
echo "model: $work/default.ictus, example: $work/example.ogg (copy to resources/models/default.ictus, resources/example/example.ogg)"
