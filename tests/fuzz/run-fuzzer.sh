#!/usr/bin/env bash
# Runs one fuzzer for SECONDS from its committed corpus (read only) and a working corpus of what it found before
# (WORK_DIR/NAME/corpus, kept between runs); a crashing input is written to WORK_DIR/NAME/artifacts/.
# Usage: run-fuzzer.sh BINARY FUZZ_DIR NAME SECONDS WORK_DIR   (ctest's fuzz.NAME and scripts/fuzz.sh call it)
set -euo pipefail
binary=$1 dir=$2 name=$3 seconds=$4 work=$5/$3
if [ ! -x "$binary" ]; then
  echo "fuzz: $binary is not built (scripts/sanitize.sh --fuzzers builds it)" >&2
  exit 1
fi
mkdir -p "$work/corpus" "$work/artifacts"
args=(-max_total_time="$seconds" -timeout=25 -rss_limit_mb=2560 -print_final_stats=1 -artifact_prefix="$work/artifacts/")
[ -f "$dir/dict/$name.dict" ] && args+=(-dict="$dir/dict/$name.dict")
[ -n "${ICTUS_FUZZ_RUNS:-}" ] && args+=(-runs="$ICTUS_FUZZ_RUNS") # stop at that many executions if sooner
[ -n "${ICTUS_FUZZ_SEED:-}" ] && args+=(-seed="$ICTUS_FUZZ_SEED") # ctest: the same mutations every run (else a new seed)
source "$(dirname "$0")/../sanitizer-options.sh"
case $name in # these reach libtorch's zip reader, whose known leak (tests/lsan.supp) needs the full, slower stack
  checkpoint|torch_archive|importer) export LSAN_OPTIONS="$LSAN_OPTIONS:fast_unwind_on_malloc=0" ;;
esac
# shellcheck disable=SC2086
exec ${ICTUS_FUZZ_WRAPPER:-} "$binary" "${args[@]}" "$work/corpus" "$dir/corpus/$name"
