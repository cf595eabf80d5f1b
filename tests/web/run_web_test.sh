#!/usr/bin/env bash
# Runs one of the web tests if what it needs is installed. A missing dependency is a skip
# (exit 77) on a developer's machine and a failure in CI (CI=true), so that CI never passes
# without the web tests having run.
# Usage: run_web_test.sh unit|e2e|ground PLANET_SERVER
set -uo pipefail
kind=$1
server=$2
web=$(cd "$(dirname "$0")/../../web" && pwd)

missing() {
  echo "$kind web test: $1 (scripts/install-deps.sh installs it)" >&2
  if [ "${CI:-}" = true ]; then
    echo "CI=true: a web test that cannot run is a failure, not a skip" >&2
    exit 1
  fi
  exit 77
}

command -v node >/dev/null || missing "node is not installed"
[ -d "$web/node_modules/three" ] || missing "web/node_modules is not installed"
cd "$web"
case "$kind" in
  unit) exec node --test test/ ;;
  e2e)
    [ -d node_modules/playwright-core ] || missing "web/node_modules/playwright-core is missing"
    [ -x /usr/bin/chromium ] || missing "/usr/bin/chromium is not installed"
    [ -f dist/index.html ] || missing "web/dist is not built"
    node e2e/viewer.e2e.mjs "$server"
    status=$?
    [ "$status" = 77 ] && missing "viewer.e2e.mjs cannot run here (see above)"
    exit "$status" ;;
  ground)
    [ -d node_modules/playwright-core ] || missing "web/node_modules/playwright-core is missing"
    [ -x /usr/bin/chromium ] || missing "/usr/bin/chromium is not installed"
    [ -f dist/index.html ] || missing "web/dist is not built"
    node e2e/ground.e2e.mjs "$server"
    status=$?
    [ "$status" = 77 ] && missing "ground.e2e.mjs cannot run here (see above)"
    exit "$status" ;;
  *) echo "usage: run_web_test.sh unit|e2e|ground PLANET_SERVER" >&2; exit 2 ;;
esac
