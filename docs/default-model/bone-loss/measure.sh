#!/usr/bin/env bash
# Session 35's measurement of the bone-loss experiment (finetune.sh): the bundled teacher and its two fine-tunes conduct
# the first 60 s of TRACKS wesnoth recordings raw, then bone-cv.py; and the Beat Consistency `generate --report` prints.
# Usage: docs/default-model/bone-loss/measure.sh WORK   (after finetune.sh WORK)
set -euo pipefail
cd "$(dirname "$0")/../../.."
work=$1
ictus=${ICTUS:-./build/trainer/ictus}
music=/usr/share/games/wesnoth/1.16/data/core/music
TRACKS=${TRACKS:-"battle breaking_the_chains elvish-theme into_the_shadows knalgan_theme suspense the_dangerous_symphony weight_of_revenge"}
MODELS=${MODELS:-full=resources/models/full.ictus bone=$work/bone-inference.ictus control=$work/control-inference.ictus}
for model in $MODELS; do
  name=${model%%=*} file=${model#*=}
  mkdir -p "$work/raw-$name"
  for t in $TRACKS; do
    bc=$($ictus generate --audio "$music/$t.ogg" --model "$file" --out "$work/raw-$name" --duration 60 --seed 1 \
      --no-smooth --no-hold-limbs --report | grep "beat consistency" | sed -E 's/.*music->motion ([0-9.]+), motion->music ([0-9.]+).*/\1\t\2/')
    printf '%s\t%s\t%s\n' "$name" "$t" "$bc" | tee -a "$work/bc.tsv"
  done
done
/usr/bin/python3 docs/default-model/bone-loss/bone-cv.py $(for model in $MODELS; do echo "${model%%=*}=$work/raw-${model%%=*}"; done)
