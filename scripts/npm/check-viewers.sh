#!/usr/bin/env bash
# Checks exported glTF files the way a new user would: imports them in Blender (Debian's `blender`, background
# mode) and plays them with three.js's GLTFLoader in headless Chromium (Debian's `chromium`). Not part of ctest
# (Blender and Chromium are large and slow to start). Prints what each viewer saw; exits non-zero on a failure.
# Usage: scripts/npm/check-viewers.sh [file.glb ...]
#   Without files it builds exporters_demo (into build-exporters/ unless ICTUS_BUILD_DIR is set) and checks its
#   .glb and .gltf. Needs: apt-get install blender chromium; npm install in scripts/npm (scripts/setup.sh does it).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  build="${ICTUS_BUILD_DIR:-$repo/build-exporters}"
  [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -G Ninja -DICTUS_BUILD_PLUGIN=OFF > /dev/null
  cmake --build "$build" --target exporters_demo -j2 > /dev/null
  demo="$(mktemp -d)"
  "$build/bench/exporters/exporters_demo" "$demo"
  files=("$demo/conductor.glb" "$demo/conductor.gltf")
fi
[ -d "$here/node_modules/three" ] || (cd "$here" && npm install --no-audit --no-fund --loglevel=error)
status=0

for f in "${files[@]}"; do
  echo "== $f"
  frames=$(node -e '
    const fs = require("fs"); const b = fs.readFileSync(process.argv[1]);
    let j = b.readUInt32LE(0) === 0x46546C67 ? JSON.parse(b.slice(20, 20 + b.readUInt32LE(12)).toString()) : JSON.parse(b);
    console.log(j.asset.extras && j.asset.extras.frames || "");' "$f")
  echo "-- Khronos glTF-Validator"
  node "$here/validate.js" "$f" || status=1
  if command -v blender > /dev/null; then
    echo "-- Blender"
    blender -b --factory-startup --python-exit-code 1 --python "$here/blender_check.py" -- "$f" $frames 2>&1 \
      | grep '^BLENDER' | grep -v '^BLENDER action conducting_marker' || status=1
  else
    echo "-- Blender: not installed (apt-get install blender)"; status=1
  fi
  if command -v chromium > /dev/null; then
    echo "-- three.js GLTFLoader in headless Chromium"
    dir="$(cd "$(dirname "$f")" && pwd)"; name="$(basename "$f")"
    port=$((20000 + RANDOM % 20000))
    node -e '
      const http = require("http"), fs = require("fs"), path = require("path");
      const [root, files, port] = process.argv.slice(1);
      const types = { ".html": "text/html", ".js": "text/javascript", ".glb": "model/gltf-binary", ".gltf": "model/gltf+json" };
      http.createServer((q, r) => {
        const u = decodeURIComponent(q.url.split("?")[0]);
        const p = u.startsWith("/files/") ? path.join(files, u.slice(7)) : path.join(root, u);
        fs.readFile(p, (e, d) => { if (e) { r.writeHead(404); r.end(); return; }
          r.writeHead(200, { "Content-Type": types[path.extname(p)] || "application/octet-stream" }); r.end(d); });
      }).listen(+port, "127.0.0.1");' "$here" "$dir" "$port" &
    server=$!
    sleep 1
    result=$(timeout 120 chromium --headless --no-sandbox --disable-gpu --virtual-time-budget=30000 --dump-dom \
      "http://127.0.0.1:$port/three_check.html?file=/files/$(node -e 'console.log(encodeURIComponent(process.argv[1]))' "$name")" 2> /dev/null \
      | grep -o '<pre id="out">[^<]*' | sed 's/<pre id="out">//' || true)
    kill "$server" 2> /dev/null || true
    echo "${result:-THREE no result}"
    case "$result" in "THREE {"*) ;; *) status=1 ;; esac
  else
    echo "-- Chromium: not installed (apt-get install chromium)"; status=1
  fi
done
exit $status
