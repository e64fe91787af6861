#!/usr/bin/env bash
# Reproduces the 50-step model (resources/models/full.ictus) that the bundled default (resources/models/default.ictus)
# is distilled from (scripts/distill-default-model.sh), from nothing but this repository:
# synthetic data -> contrastive stage -> diffusion stage -> inference copy -> evaluation under the corrected protocol
# -> the real-recording check. The sizes below are the ones of the bundled model (resources/models/README.md has
# the figures and wall times); every stage resumes where it stopped when run again.
# Usage: scripts/train-default-model.sh [work-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/ictus-v2}
ictus=${ICTUS:-./build/trainer/ictus}
HOURS=${HOURS:-5}
SEED=${SEED:-2026}
CONTRASTIVE_STEPS=${CONTRASTIVE_STEPS:-218}
FEATURE_STEPS=${FEATURE_STEPS:-100}
DIFFUSION_STEPS=${DIFFUSION_STEPS:-5000}
LOCAL_KERNEL=${LOCAL_KERNEL:-0}  # frames of the denoiser's temporal convolution after each layer (0: the reference layout, as bundled)
BEAT_PHASE=${BEAT_PHASE:-2}      # 2: beat and bar phase (--bar-phase), as bundled; 1: beat phase only (--beat-phase); 0: the reference's condition
BEAT_STEPS=${BEAT_STEPS:-6000}   # steps of the beat network that finds the condition's beats and bars (train-beats)
BEAT_FROM=${BEAT_FROM:-truth}    # where training takes the beats from: truth (truth.json, as bundled) or tracker (as generation does)
MUSIC_ENCODER=${MUSIC_ENCODER:-} # empty: train the music encoder (contrastive stage); a model file: take its frozen music encoder
BEATS=${BEATS:-}                 # empty: train the beat network; a model file: take its beat network instead (the bundled model's
                                 # was trained on this very music: the generator's music does not depend on its conductor)
WEIGHTS=${WEIGHTS:-}   # empty: the moving average (EMA 0.995); --raw-weights for the raw weights
W_BONE=${W_BONE:-0}    # weight of the limbs' length term (train-diffusion --w-bone; 0 as bundled, session 36 tried 10)
W_BONE_BELOW=${W_BONE_BELOW:-1} # that term only at noise levels t / T below this (--w-bone-below; 1: every level)
SYNTH=${SYNTH:-$ictus} # the ictus that writes the data: another commit's build reproduces that commit's generator
mkdir -p "$work"

[ -d "$work/data/train" ] || $SYNTH synth-data --out "$work/data" --hours "$HOURS" --seed "$SEED" --audio
if [ -z "$MUSIC_ENCODER" ]; then
  $ictus train-contrastive --data "$work/data" --out "$work/m2snet.ictus" --resume --steps "$CONTRASTIVE_STEPS" --batch 8 \
    --window 6 --clip-seconds 2 --seed "$SEED" --shuffle --val-every 50 --log-every 10 --checkpoint-every 25
  MUSIC_ENCODER="$work/m2snet.ictus"
fi
# A second, independent ST-GCN for the evaluation's features (never used in the model's own loss).
$ictus train-contrastive --data "$work/data" --out "$work/features.ictus" --resume --steps "$FEATURE_STEPS" --batch 8 \
  --window 6 --clip-seconds 2 --seed $((SEED + 1)) --shuffle --val-every 50 --log-every 10 --checkpoint-every 25 --threads 1
$ictus train-diffusion --data "$work/data" --music-encoder "$MUSIC_ENCODER" --out "$work/default.ictus" --resume \
  --steps "$DIFFUSION_STEPS" --layers 4 --positions 180 --window 6 --batch 16 --lr 5e-4 --ema 0.995 --w-feat 0 \
  --w-bone "$W_BONE" --w-bone-below "$W_BONE_BELOW" --seed "$SEED" --checkpoint-every 250 --keep-every 1000 --val-every 250 --log-every 50 --local-kernel "$LOCAL_KERNEL" \
  $([ "$BEAT_PHASE" = 1 ] && echo --beat-phase --beat-phase-from "$BEAT_FROM") $([ "$BEAT_PHASE" = 2 ] && echo --bar-phase --beat-phase-from "$BEAT_FROM")
$ictus strip "$work/default.ictus" --out "$work/default-inference.ictus" $WEIGHTS
if [ "$BEAT_PHASE" != 0 ]; then
  # The beat network on the same data's true beats and downbeats, then put into the model (it finds the condition's beats).
  if [ -z "$BEATS" ]; then
    $ictus train-beats --data "$work/data" --out "$work/beats.ictus" --resume --steps "$BEAT_STEPS" --channels 48 --layers 8 \
      --seed "$SEED" --threads 1 --val-every 500 --checkpoint-every 500 --log-every 100
    BEATS="$work/beats.ictus"
  fi
  $ictus attach-beats --model "$work/default-inference.ictus" --beats "$BEATS" --out "$work/default-inference.ictus"
fi
$ictus evaluate --data "$work/data" --split test --model "$work/default-inference.ictus" --features "$work/features.ictus" \
  --steps 20 --smooth --guidance 1 --json "$work/eval.json" --report "$work/report.html" --log "$work/default.ictus.log.jsonl"
# As generate and the plugin use this model by default (the model card's first row): guidance 2 (evaluate's default
# for a model trained for guidance, written out here) and 50 DDIM steps.
$ictus evaluate --data "$work/data" --split test --model "$work/default-inference.ictus" --features "$work/features.ictus" \
  --steps 50 --smooth --guidance 2 --json "$work/eval-guided.json"
# A real orchestral recording not made by the generator (Debian's wesnoth-1.16-music, GPL): beat timeline and report.
real=/usr/share/games/wesnoth/1.16/data/core/music/the_dangerous_symphony.ogg
[ -f "$real" ] && $ictus generate --audio "$real" --model "$work/default-inference.ictus" --out "$work/real" --duration 60 --report
# The bundled example piece: 45 s of a test-split folder's rendered music (never trained on), as Ogg Vorbis.
[ -f "$work/example.ogg" ] || ffmpeg -loglevel error -y -i "$work/data/test/0/audio.wav" -t 45 -c:a libvorbis -q:a 4 "$work/example.ogg"
echo "model: $work/default-inference.ictus, example: $work/example.ogg (copy to resources/models/full.ictus, resources/example/example.ogg; then scripts/distill-default-model.sh)"
