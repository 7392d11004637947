#!/usr/bin/env bash
# Browser CI for selvedge-web, on a fresh Debian machine (as root) or a warm one: installs what
# is missing, lints the core and the demo for wasm32, builds the page, runs the wasm-bindgen
# tests in headless Chromium (WebGPU; SwiftShader without a GPU) and the end-to-end test of the
# page (playwright-core driving the system Chromium). Idempotent.
#
#   examples/web/ci.sh
#
# Environment: SCREENSHOT (where the e2e test saves the page; default
# examples/web/e2e/out/page.png), WASM_BINDGEN_TEST_TIMEOUT (seconds per wasm test run, default
# 300), E2E_RUN_TIMEOUT_MS (per page run, default 120000).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"
start=$SECONDS
step() { echo "== web ci [$((SECONDS - start))s]: $*"; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }
apt_updated=0
apt_install() {
  if [ "$apt_updated" = 0 ]; then
    as_root apt-get update -qq
    apt_updated=1
  fi
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$@"
}

step "tools"
if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then
  apt_install chromium chromium-driver
fi
if ! command -v npm >/dev/null || ! command -v node >/dev/null; then
  apt_install nodejs npm
fi
if ! command -v python3 >/dev/null; then
  apt_install python3
fi
rustup target add wasm32-unknown-unknown
# The CLI must match the wasm-bindgen in Cargo.lock (0.2.130); it brings the test runner too.
if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen 0.2.130" ] ||
  [ "$(wasm-bindgen-test-runner --version 2>/dev/null || true)" != "wasm-bindgen-test-runner 0.2.130" ]; then
  # --locked first (the CLI's own lock file); where the registry lacks a version it pins (seen:
  # webpki-roots 1.0.11), resolve against what the registry has. --debug: it compiles in 98 s
  # instead of 183 s here and runs the page's and the tests' bindgen ~2 s slower in all.
  cargo install --debug --locked --force wasm-bindgen-cli --version 0.2.130 ||
    cargo install --debug --force wasm-bindgen-cli --version 0.2.130
fi
echo "$(/usr/bin/chromium --version 2>/dev/null), $(/usr/bin/chromedriver --version | cut -d' ' -f1-2)," \
  "node $(node --version), $(wasm-bindgen --version)"
(cd "$here/e2e" && npm ci --no-audit --no-fund --loglevel=error)

step "clippy (wasm32): the core and the demo"
cargo clippy -p selvedge -p selvedge-web --target wasm32-unknown-unknown -- -D warnings
cargo clippy -p selvedge-web --target wasm32-unknown-unknown --all-targets -- -D warnings

step "build the page"
# The dev profile: the wasm-bindgen tests below reuse its dependencies (a release page is
# `examples/web/build.sh` as it is).
PROFILE="${PROFILE:-dev}" "$here/build.sh"

step "wasm-bindgen tests in headless Chromium (GPU pipeline vs the CPU path in wasm)"
CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner \
  CHROMEDRIVER=/usr/bin/chromedriver \
  WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-300}" \
  cargo test -p selvedge-web --target wasm32-unknown-unknown

step "end-to-end test of the page"
export SCREENSHOT="${SCREENSHOT:-$here/e2e/out/page.png}"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
set +e
(cd "$here/e2e" && timeout 600 npm test --silent) >"$log" 2>&1
rc=$?
set -e
# The result lines (what the page printed) and the summary; everything on failure.
if [ "$rc" = 0 ]; then
  grep -E '^# (e2e |tests |pass |fail )|^(not )?ok ' "$log" || true
else
  cat "$log"
  echo "== web ci: the end-to-end test failed (exit $rc)"
  exit "$rc"
fi

step "all passed"
