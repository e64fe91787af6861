#!/usr/bin/env bash
# The sanitized build: clang with AddressSanitizer, UBSan and libFuzzer's coverage, in build/sanitize (beside build/).
#   scripts/sanitize.sh --fuzzers   builds the fuzz targets only (ctest's fuzz.build does this)
#   scripts/sanitize.sh --test      builds everything and runs every test under the sanitizers (scripts/test.sh --sanitize)
#   --build-dir DIR                 another tree than build/sanitize
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build/sanitize mode=
while [ $# -gt 0 ]; do
  case $1 in
    --fuzzers|--test) mode=$1 ;;
    --build-dir) dir=$2; shift ;;
    *) echo "usage: scripts/sanitize.sh --fuzzers|--test [--build-dir DIR]" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$mode" ] || { echo "usage: scripts/sanitize.sh --fuzzers|--test [--build-dir DIR]" >&2; exit 2; }
command -v clang++ >/dev/null || { echo "sanitize: clang++ not found (apt install clang)" >&2; exit 1; }
if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DICTUS_SANITIZE=ON -DICTUS_BUILD_BENCH=OFF
fi
start=$(date +%s)
if [ "$mode" = --fuzzers ]; then
  cmake --build "$dir" --parallel "$(nproc)" --target ictus_fuzzers
  echo "sanitize: fuzzers built in $dir in $(( $(date +%s) - start )) s"
  exit 0
fi
cmake --build "$dir" --parallel "$(nproc)"
echo "sanitize: built in $(( $(date +%s) - start )) s"
source tests/sanitizer-options.sh
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
cd "$dir"
ctest --output-on-failure --parallel "$(nproc)" --timeout 3600
