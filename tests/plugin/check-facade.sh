#!/usr/bin/env bash
# The plugin reaches the engine only through its front door: every engine header a plugin source includes is an
# ictus/... one (engine/include/ictus), never an engine module's own (core/, audio/, data/, beats/, ...).
# Usage: check-facade.sh PLUGIN_SOURCE_DIR   (ctest's plugin.IncludesOnlyTheEngineFrontDoor)
set -euo pipefail
found=$(grep -rnE '#\s*include\s+"(api|audio|beats|core|data|diffusion|metrics|models)/' "$1" || true)
if [ -n "$found" ]; then
  echo "plugin sources include engine internals (use ictus/... headers):"
  echo "$found"
  exit 1
fi
echo "plugin: only ictus/... engine headers: $(grep -rhoE '"ictus/[A-Za-z]+\.h"' "$1" | tr -d '"' | sort -u | tr '\n' ' ')"
