#!/usr/bin/env bash
# Builds the demo and serves it on http://127.0.0.1:${PORT:-8080}/ (open it in a browser with
# WebGPU; on Linux: chromium --enable-unsafe-webgpu).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
"$here/build.sh"
port="${PORT:-8080}"
echo "serving $here on http://127.0.0.1:$port/  (Ctrl-C stops)"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory "$here"
