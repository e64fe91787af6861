#!/usr/bin/env bash
# Builds Ictus (through setup.sh) and runs every test with ctest. Exits non-zero when any test fails.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 1800
