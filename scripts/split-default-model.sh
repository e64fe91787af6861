#!/usr/bin/env bash
# Converts the bundled 16-step student (resources/models/default.ictus, made by scripts/distill-default-model.sh) into
# the split stylization (issue 29 item 2, session 28): `ictus distill --split-stylization` on a distilled model is one
# round at its own 16 steps, unguided, in which the copy (each block's music Linear starting as its emb Linear) learns
# to take each step as the original does, while the music's part of every scale and shift is computed once per
# window instead of at every step. The data is the bundled model's recipe (synth-data --hours 5 --seed 2026); the run
# resumes where it stopped when run again. Then it is evaluated beside the original on unseen clips of another seed
# (synth-data --hours 2 --seed 99, its train folders as the test split, as the model card does) and on the real
# recordings of the model card.
# Usage: scripts/split-default-model.sh [work-dir]     (STEPS: optimizer steps, 4000; MODEL: the model to convert)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/ictus-split}
ictus=${ICTUS:-./build/trainer/ictus}
model=${MODEL:-resources/models/default.ictus}
STEPS=${STEPS:-4000}
SEED=${SEED:-2026}
mkdir -p "$work"
[ -d "$work/data/train" ] || $ictus synth-data --out "$work/data" --hours 5 --seed "$SEED"
$ictus distill --model "$model" --split-stylization --data "$work/data" --out "$work/split.ictus" --resume \
  --round-steps "$STEPS" --batch 16 --lr 1e-4 --seed "$SEED" --checkpoint-every 200 --keep-every 1000 \
  --val-every 400 --log-every 50
$ictus strip "$work/split.ictus" --out "$work/split-inference.ictus"
[ "${EVALUATE:-1}" = 1 ] || exit 0
ICTUS=$ictus SEED=$SEED scripts/measure-models.sh "$work" "$work/split-inference.ictus" "$model"
echo "measured: $work/eval-unseen.json (session 28 kept the per-frame default: see the model card)"
