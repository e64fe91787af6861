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
# ROUND_STEPS is one count for every round or one for each, as distill's --round-steps: 2400,1200,1200;
# GUIDANCE_INTERVAL="LOW HIGH" folds the teacher's guidance in only at those steps, as distill's --guidance-interval;
# ALWAYS_GUIDED="K ..." also at these keypoints at every step, as distill's --always-guided: GUIDANCE_INTERVAL="0 0.5"
# ALWAYS_GUIDED="7 9" made session 37's student, measured and not bundled, the model card's "Session 37")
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
  --rounds "$ROUNDS" --round-steps "$ROUND_STEPS" ${GUIDANCE_INTERVAL:+--guidance-interval $GUIDANCE_INTERVAL} \
  ${ALWAYS_GUIDED:+--always-guided $ALWAYS_GUIDED} --batch 16 --lr 1e-4 --seed "$SEED" --checkpoint-every 200 \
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
# The teacher as generate runs it (50 steps, guidance 2) and each round's student at its own steps, unguided, on
# held-out clips of another seed and on the real recordings (wesnoth-1.16-music).
ICTUS=$ictus SEED=$SEED scripts/measure-models.sh "$work" "$teacher" "${students[@]}"
echo "bundled: $work/fast-16-steps.ictus -> resources/models/default.ictus, $work/fast-8-steps.ictus -> resources/models/fast.ictus"
