#!/usr/bin/env bash
# Issue 28: the beat network on 11.6 h of recorded-sounding music (session 22's recipe: synth-data --hours 12.8833
# --seed 2028 --audio, its 695 train clips, the bundled model's 5 h set's 15 val clips for validation; train-beats 6000
# steps, 48 channels, 8 layers, seed 2026, one thread), then put into the bundled model with the decoder's tempo prior
# centred at each of PRIORS (attach-beats --preferred-bpm) and each candidate measured as the model card does on the 31
# real recordings (docs/default-model/real-recordings.sh: Beat Consistency to the beat tracker's beats, the motion's
# statistics) and by issue 28's label-free consistency (docs/beats/consistency.sh).
# Usage: scripts/beat-network.sh [work-dir]   (PRIORS="100 80 70", MODEL: the model to attach to; the run resumes)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/ictus-beats}
ictus=${ICTUS:-./build/trainer/ictus}
model=${MODEL:-resources/models/default.ictus}
PRIORS=${PRIORS:-100 80 70}
mkdir -p "$work"
[ -d "$work/data12/train" ] || $ictus synth-data --out "$work/data12" --hours 12.8833 --seed 2028 --audio
[ -d "$work/data5/val" ] || $ictus synth-data --out "$work/data5" --hours 5 --seed 2026
mkdir -p "$work/root"
[ -e "$work/root/train" ] || ln -s ../data12/train "$work/root/train"
[ -e "$work/root/val" ] || ln -s ../data5/val "$work/root/val"
$ictus train-beats --data "$work/root" --out "$work/beats.ictus" --resume --steps 6000 --channels 48 --layers 8 \
  --seed 2026 --threads 1 --val-every 500 --checkpoint-every 500 --log-every 100
for bpm in $PRIORS; do
  candidate="$work/default-beats-$bpm.ictus"
  [ -f "$candidate" ] || $ictus attach-beats --model "$model" --beats "$work/beats.ictus" --out "$candidate" \
    --preferred-bpm "$bpm"
  [ -f "$work/real-$bpm/stats.json" ] || ICTUS=$ictus docs/default-model/real-recordings.sh "$candidate" "$work/real-$bpm"
done
[ -f "$work/real-bundled/stats.json" ] || ICTUS=$ictus docs/default-model/real-recordings.sh "$model" "$work/real-bundled"
