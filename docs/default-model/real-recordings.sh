#!/usr/bin/env bash
# The model card's real-recording check (issue 27): a model conducts the first 60 s of 31 orchestral recordings of
# Debian's wesnoth-1.16-music (GPL-2+, not made by our generator) as `ictus generate --duration 60 --seed 1` presents
# it, then the motion's statistics against ConductorMotion100's (motion-stats.py) and its Beat Consistency to the
# beat tracker's beats (what --report prints), one row per track in OUT/bc.tsv and their mean.
# Usage: docs/default-model/real-recordings.sh MODEL OUT   (apt-get install wesnoth-1.16-music first;
#        GUIDANCE=G for another guidance scale than generate's default, STEPS=N for another number of steps,
#        SEED=S for another seed than 1, SEED=each for a seed per track, 1..31 in the order below: every track of one
#        seed starts from the same noise and so gets the same camera, session 29; GENERATE_ARGS="..." for any other
#        options of generate, e.g. "--guidance-interval 0 0.5")
set -euo pipefail
cd "$(dirname "$0")/../.."
model=$1 out=$2
ictus=${ICTUS:-./build/trainer/ictus}
music=/usr/share/games/wesnoth/1.16/data/core/music
# Every track of the package that lasts 60 s or more (31 of its 41 files; frantic-old is an older take of frantic).
tracks=(battle-epic battle breaking_the_chains casualties_of_war elvish-theme frantic heroes_rite into_the_shadows
  journeys_end knalgan_theme knolls legends_of_the_north love_theme loyalists northern_mountains northerners
  nunc_dimittis return_to_wesnoth revelation siege_of_laurelmor silvan_sanctuary suspense the_city_falls
  the_dangerous_symphony the_deep_path the_king_is_dead traveling_minstrels underground vengeful wanderer
  weight_of_revenge)
[ -d "$music" ] || { echo "error: $music is missing (apt-get install wesnoth-1.16-music)" >&2; exit 1; }
mkdir -p "$out"
printf 'track\tmusic->motion\tmotion->music\n' > "$out/bc.tsv"
index=0
for t in "${tracks[@]}"; do
  index=$((index + 1))
  seed=${SEED:-1}
  [ "$seed" = each ] && seed=$index
  line=$($ictus generate --audio "$music/$t.ogg" --model "$model" --out "$out" --duration 60 --seed "$seed" ${GUIDANCE:+--guidance "$GUIDANCE"} ${STEPS:+--steps "$STEPS"} ${GENERATE_ARGS:-} --report | grep "beat consistency")
  bc=$(echo "$line" | sed -E 's/.*music->motion ([0-9.]+), motion->music ([0-9.]+) to the beat tracker.*/\1\t\2/')
  printf '%s\t%s\n' "$t" "$bc" | tee -a "$out/bc.tsv"
done
awk -F'\t' 'NR > 1 { a += $2; b += $3; n++ } END { printf "mean of %d tracks\t%.3f\t%.3f\n", n, a / n, b / n }' "$out/bc.tsv" | tee -a "$out/bc.tsv"
find "$out" -maxdepth 1 -name '*.npy' | sort > "$out/motions.txt"
/usr/bin/python3 docs/default-model/motion-stats.py --json "$out/stats.json" $(cat "$out/motions.txt")
