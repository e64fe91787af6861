#!/usr/bin/env bash
# Runs every fuzzer of tests/fuzz for SECONDS each (default 600), one after another, from the committed corpus and the
# working corpus in build/sanitize/tests/fuzz/fuzz-runs/NAME/corpus (kept between runs); prints each one's executions,
# coverage and result. Builds the fuzzers first (scripts/sanitize.sh --fuzzers). Usage: scripts/fuzz.sh [SECONDS] [NAME...]
# ICTUS_FUZZ_RUNS=1000000 also stops each one at a million executions if it gets there sooner.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}; shift || true
[ -n "${ICTUS_FUZZ_NO_BUILD:-}" ] || ./scripts/sanitize.sh --fuzzers || exit 1 # ICTUS_FUZZ_NO_BUILD=1: as built
bin=build/sanitize/tests/fuzz work=build/sanitize/tests/fuzz/fuzz-runs
names=("$@")
[ ${#names[@]} -gt 0 ] || names=($(ls "$bin" | sed -n 's/^fuzz_\(.*\)$/\1/p' | grep -v make_seeds))
failed=0
for name in "${names[@]}"; do
  log=$work/$name.log
  mkdir -p "$work"
  wrapper=; [ "$name" = plugin_state ] && command -v xvfb-run >/dev/null && wrapper="xvfb-run -a"
  ICTUS_FUZZ_WRAPPER=$wrapper tests/fuzz/run-fuzzer.sh "$bin/fuzz_$name" tests/fuzz "$name" "$seconds" "$work" >"$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1)
  corpus=$(ls "$work/$name/corpus" | wc -l)
  printf '%-15s %s  executions %s  %s  %s  corpus %s  (%s)\n' "$name" "$([ $rc -eq 0 ] && echo ok || echo FAILED)" \
    "${runs:-?}" "${cov:-cov: ?}" "${ft:-ft: ?}" "$corpus" "$log"
  [ $rc -eq 0 ] || failed=1
done
exit $failed
