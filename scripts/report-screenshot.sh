#!/usr/bin/env bash
# Regenerates docs/report.png: the `generate --report` page of the bundled example piece, paused 9.3 s in, as
# headless Chromium shows it (1100 px window, scaled to 1000 px wide with FFmpeg), the bundled model at its own steps.
# Needs build/ and chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
./build/trainer/ictus generate --audio resources/example/example.ogg --out "$out" --duration 20 --report >/dev/null
chromium --headless --no-sandbox --disable-gpu --user-data-dir="$out/profile" --force-device-scale-factor=1 --hide-scrollbars \
  --virtual-time-budget=1000 --window-size=1100,1390 --screenshot="$out/shot.png" "file://$out/example.report.html#t=9.3" 2>/dev/null
ffmpeg -loglevel error -y -i "$out/shot.png" -vf scale=1000:-1 docs/report.png
echo "wrote docs/report.png"
