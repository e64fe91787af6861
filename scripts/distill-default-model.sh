#!/usr/bin/env bash
# Distils the 50-step model (resources/models/full.ictus) into the bundled default, its 16-step student
# (resources/models/default.ictus), and the 8-step resources/models/fast.ictus (issue 29, session 27): progressive
# distillation with its guidance (2, generate's default for it) folded in, 64 -> 32 -> 16 -> 8 steps in rounds of
# 2400, 1200 and 1200 optimizer steps (the first, which folds the guidance in, is the hard one), each round's student kept
# (fast.stepN.ictus, a normal model with its own schedule) and teaching the next. The data is the bundled model's
# recipe (synth-data --hours 5 --seed 2026); the run resumes where it stopped when run again.
# Then the students (inference copies) are evaluated beside the teacher on unseen clips of another seed (synth-data --hours 2
# --seed 99, its train folders as the test split, as the model card does).
# Usage: scripts/distill-default-model.sh [work-dir]     (ROUND_STEPS, STUDENT_STEPS, ROUNDS to change the recipe;
# ROUND_STEPS is one count for every round or one for each, as distill's --round-steps: 2400,1200,1200)
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-/tmp/ictus-distill}
ictus=${ICTUS:-./build/trainer/ictus}
teacher=${TEACHER:-resources/models/full.ictus}
ROUND_STEPS=${ROUND_STEPS:-2400,1200,1200}
STUDENT_STEPS=${STUDENT_STEPS:-8}
ROUNDS=${ROUNDS:-3}
SEED=${SEED:-2026}
mkdir -p "$work"
[ -d "$work/data/train" ] || $ictus synth-data --out "$work/data" --hours 5 --seed "$SEED"
$ictus distill --model "$teacher" --data "$work/data" --out "$work/fast.ictus" --resume --student-steps "$STUDENT_STEPS" \
  --rounds "$ROUNDS" --round-steps "$ROUND_STEPS" --batch 16 --lr 1e-4 --seed "$SEED" --checkpoint-every 200 \
  --val-every 400 --log-every 50
# Inference copies of each round's student (no optimizer state: loads in 0.14 s instead of 0.5 s), named by steps.
students=()
IFS=, read -ra per_round <<< "$ROUND_STEPS"
end=0
for r in $(seq 1 "$ROUNDS"); do
  end=$((end + ${per_round[r - 1]:-${per_round[0]}}))
  steps=$((STUDENT_STEPS << (ROUNDS - r)))
  $ictus strip "$work/fast.step$end.ictus" --out "$work/fast-$steps-steps.ictus"
  students+=("$work/fast-$steps-steps.ictus")
done
[ "${EVALUATE:-1}" = 1 ] || exit 0
# Held-out clips of another seed, and an independent ST-GCN for FGD (never used by the distillation).
[ -d "$work/eval99/train" ] || $ictus synth-data --out "$work/eval99" --hours 2 --seed 99
mkdir -p "$work/unseen"
[ -e "$work/unseen/test" ] || ln -s ../eval99/train "$work/unseen/test"   # the FGD floor draws from train and val
[ -e "$work/unseen/train" ] || ln -s ../data/train "$work/unseen/train"
[ -e "$work/unseen/val" ] || ln -s ../data/val "$work/unseen/val"
[ -f "$work/features.ictus" ] || $ictus train-contrastive --data "$work/data" --out "$work/features.ictus" --steps 100 \
  --batch 8 --window 6 --clip-seconds 2 --seed $((SEED + 1)) --shuffle --val-every 50 --log-every 10 --checkpoint-every 25 \
  --threads 1
# The teacher as generate runs it (50 steps, guidance 2), each round's student at its own steps, unguided.
$ictus evaluate --data "$work/unseen" --split test --model "$teacher" --baseline "${students[@]}" \
  --features "$work/features.ictus" --smooth --fgd-floor 200 --json "$work/eval-unseen.json"
# The real-recording check of the model card (apt-get install wesnoth-1.16-music), teacher and students.
if [ -d /usr/share/games/wesnoth/1.16/data/core/music ]; then
  for m in "$teacher" "${students[@]}"; do
    ICTUS=$ictus docs/default-model/real-recordings.sh "$m" "$work/real-$(basename "$m" .ictus)"
  done
fi
echo "bundled: $work/fast-16-steps.ictus -> resources/models/default.ictus, $work/fast-8-steps.ictus -> resources/models/fast.ictus"
