#!/usr/bin/env bash
# Session 36's run: the bundled teacher's recipe (resources/models/README.md, "Commands that made it": the same 5 h of
# data as commit cb6f3cd's generator writes it, seed 2026, 5000 steps, its music encoder) trained from scratch with the
# limbs' length term (--w-bone 10), then given the bundled beat network; so that the term is the only difference
# from resources/models/full.ictus. Then the 31 recordings as presented (real-recordings.sh) and raw (bone-cv.py).
# Usage: OLD=OLDTREE/build/trainer/ictus docs/default-model/bone-loss/full-run.sh WORK   (OLD: commit cb6f3cd's ictus
#   executable, built as below; WORK and OLD relative to the repository's root)
#   git worktree add OLDTREE cb6f3cd && cmake -S OLDTREE -B OLDTREE/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
#     -DICTUS_BUILD_PLUGIN=OFF -DICTUS_BUILD_TESTS=OFF -DICTUS_BUILD_BENCH=OFF && ninja -C OLDTREE/build ictus
#   W_BONE=W (default 10) and W_BONE_BELOW=F (default 1) pass on to train-default-model.sh
set -euo pipefail
cd "$(dirname "$0")/../../.."
work=${1:?usage: OLD=... full-run.sh WORK}
ictus=${ICTUS:-./build/trainer/ictus}
OLD=${OLD:?a build of commit cb6f3cd\'s ictus (see the usage above)}
SYNTH=$OLD W_BONE=${W_BONE:-10} W_BONE_BELOW=${W_BONE_BELOW:-1} MUSIC_ENCODER=resources/models/full.ictus BEATS=resources/models/full.ictus \
  ICTUS=$ictus scripts/train-default-model.sh "$work"
docs/default-model/real-recordings.sh "$work/default-inference.ictus" "$work/real31"
MODELS="bone=$work/default-inference.ictus" docs/default-model/bone-loss/measure.sh "$work"
