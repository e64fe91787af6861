#!/usr/bin/env bash
# The model card's two checks of MODEL and the BASELINEs beside it: on held-out synthetic clips (synth-data --hours 2
# --seed 99, its train folders as WORK/unseen's test split, the FGD floor drawn from the training data in WORK/data;
# an independent ST-GCN for FGD, WORK/features.ictus, never used by any training) into WORK/eval-unseen.json, and on
# the 31 real recordings (docs/default-model/real-recordings.sh, when wesnoth-1.16-music is installed) into
# WORK/real-NAME/. Usage: scripts/measure-models.sh WORK MODEL [BASELINE ...]   (ICTUS; SEED: the training data's)
set -euo pipefail
cd "$(dirname "$0")/.."
work=$1
shift
ictus=${ICTUS:-./build/trainer/ictus}
SEED=${SEED:-2026}
[ -d "$work/eval99/train" ] || $ictus synth-data --out "$work/eval99" --hours 2 --seed 99
mkdir -p "$work/unseen"
[ -e "$work/unseen/test" ] || ln -s ../eval99/train "$work/unseen/test"
[ -e "$work/unseen/train" ] || ln -s ../data/train "$work/unseen/train"
[ -e "$work/unseen/val" ] || ln -s ../data/val "$work/unseen/val"
[ -f "$work/features.ictus" ] || $ictus train-contrastive --data "$work/data" --out "$work/features.ictus" --steps 100 \
  --batch 8 --window 6 --clip-seconds 2 --seed $((SEED + 1)) --shuffle --val-every 50 --log-every 10 \
  --checkpoint-every 25 --threads 1
model=$1
shift
$ictus evaluate --data "$work/unseen" --split test --model "$model" ${1:+--baseline "$@"} \
  --features "$work/features.ictus" --smooth --fgd-floor 200 --json "$work/eval-unseen.json"
if [ -d /usr/share/games/wesnoth/1.16/data/core/music ]; then
  for m in "$model" "$@"; do
    ICTUS=$ictus docs/default-model/real-recordings.sh "$m" "$work/real-$(basename "$m" .ictus)"
  done
fi
