#!/usr/bin/env bash
# Builds Ictus (through setup.sh) and runs every test with ctest. Exits non-zero when any test fails.
# --sanitize: instead, builds build/sanitize with clang, AddressSanitizer and UBSan and runs every test there.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
if [ "${1:-}" = --sanitize ]; then
  exec ./scripts/sanitize.sh --test
fi
# OpenMP threads that spin while idle starve the other test running beside them on 2 cores.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 1800
