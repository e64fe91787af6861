#!/usr/bin/env bash
# Session 35's experiment: does train-diffusion's bone-length term (--w-bone) make the model's arms rigid?
# The bundled teacher (resources/models/full.ictus) fine-tuned on one hour of new synthetic data (seed 2031, never
# trained on) for STEPS steps, twice: with --w-bone W and, as the control, without it (so that what the fine-tune
# itself does is told apart from what the term does). Then each conducts the first 60 s of TRACKS wesnoth recordings
# raw (--no-smooth --no-hold-limbs) for the limbs' coefficient of variation (bone-cv.py).
# Usage: docs/default-model/bone-loss/finetune.sh WORK   (STEPS=1200 W=1 to change; RUNS=bone for the first run only)
set -euo pipefail
cd "$(dirname "$0")/../../.."
work=$1
ictus=${ICTUS:-./build/trainer/ictus}
STEPS=${STEPS:-1200}
W=${W:-1}
mkdir -p "$work"
[ -d "$work/data/train" ] || $ictus synth-data --out "$work/data" --hours 1 --seed 2031 --audio
RUNS=${RUNS:-bone control}
for run in $RUNS; do
  weight=$W
  [ $run = control ] && weight=0
  $ictus train-diffusion --data "$work/data" --init resources/models/full.ictus --music-encoder resources/models/full.ictus \
    --out "$work/$run.ictus" --resume --steps "$STEPS" --window 6 --batch 16 --lr 2e-4 --ema 0.995 --w-feat 0 \
    --w-bone "$weight" --bar-phase --beat-phase-from truth --seed 2031 --checkpoint-every 200 --val-every 200 \
    --log-every 50
  $ictus strip "$work/$run.ictus" --out "$work/$run-inference.ictus"
  $ictus attach-beats --model "$work/$run-inference.ictus" --beats resources/models/full.ictus --out "$work/$run-inference.ictus"
done
