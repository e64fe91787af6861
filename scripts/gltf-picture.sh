#!/usr/bin/env bash
# Regenerates docs/gltf-blender.png: the example piece's first 8 s exported as glTF by `ictus generate --gltf` and
# imported into Blender (Debian's `blender`, background mode, Cycles on the CPU), four frames side by side.
# Needs: scripts/setup.sh run, apt-get install blender. Not part of ctest (Blender is large and slow to start).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$repo/build/trainer/ictus" generate --audio "$repo/resources/example/example.ogg" --duration 8 --out "$work" --gltf \
  > /dev/null 2>&1
blender -b --factory-startup --python-exit-code 1 --python "$repo/scripts/npm/blender_picture.py" -- \
  "$work/example.glb" "$repo/docs/gltf-blender.png" 30 90 150 210 2>&1 | grep '^BLENDER'
