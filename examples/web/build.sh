#!/usr/bin/env bash
# Builds the demo page's wasm module into examples/web/pkg (cargo + wasm-bindgen; no wasm-pack).
#   examples/web/build.sh            release build
#   PROFILE=dev examples/web/build.sh  debug build (faster to compile, slower to run)
set -euo pipefail
cd "$(dirname "$0")/../.."
profile="${PROFILE:-release}"
case "$profile" in
  release) flag=--release; dir=release ;;
  dev) flag=; dir=debug ;;
  *) echo "PROFILE must be release or dev" >&2; exit 2 ;;
esac
cargo build --target wasm32-unknown-unknown -p selvedge-web $flag
target_dir="${CARGO_TARGET_DIR:-$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')}"
wasm-bindgen --target web --out-dir examples/web/pkg \
  "$target_dir/wasm32-unknown-unknown/$dir/selvedge_web.wasm"
echo "built examples/web/pkg ($(du -h examples/web/pkg/selvedge_web_bg.wasm | cut -f1) wasm)"
