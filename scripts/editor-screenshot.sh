#!/usr/bin/env bash
# Regenerates docs/editor.png and docs/editor-refining.png (the take being refined after the host stopped): the
# plugin's editor under Xvfb, as a host loads it (the bundled default model),
# conducting the example piece (resources/example/example.ogg) stopped at 9.3 s. Builds test_plugin (unless
# --no-build) and runs its EditorScreenshot test, which also writes the editor at rest, at 720 x 480 and 1600 x 1000,
# and with the Standalone's controls, into ${ICTUS_EDITOR_SCREENSHOTS:-build/editor-screenshots}/.
#   scripts/editor-screenshot.sh [--no-build]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${ICTUS_EDITOR_SCREENSHOTS:-$PWD/build/editor-screenshots}"
mkdir -p "$out"
if [[ "${1:-}" != --no-build ]]; then
  cmake --build build --target test_plugin
fi
cache="$(mktemp -d "${TMPDIR:-/tmp}/editor-screenshot-cache.XXXXXX")"
trap 'rm -rf "$cache"' EXIT
ICTUS_EDITOR_SCREENSHOTS="$out" ICTUS_CACHE_DIR="$cache" ICTUS_DEFAULT_MODEL="$PWD/resources/models/default.ictus" \
  xvfb-run -a -s "-screen 0 1920x1200x24" build/tests/plugin/test_plugin --gtest_filter='EditorScreenshot.*'
cp "$out/editor.png" docs/editor.png
cp "$out/editor-refining.png" docs/editor-refining.png
echo "wrote docs/editor.png, docs/editor-refining.png (and $out/*.png)"
