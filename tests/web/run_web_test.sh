#!/usr/bin/env bash
# Runs one of the web tests if what it needs is installed. A missing dependency is a skip
# (exit 77) on a developer's machine and a failure in CI (CI=true), so that CI never passes
# without the web tests having run.
# Usage: run_web_test.sh unit|e2e|ground|cesium|tiles3d PLANET_SERVER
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
# An end-to-end test in headless Chromium: the script and the built page it opens.
browser_test() {
  [ -d node_modules/playwright-core ] || missing "web/node_modules/playwright-core is missing"
  [ -x /usr/bin/chromium ] || missing "/usr/bin/chromium is not installed"
  [ -f "dist/$2" ] || missing "web/dist/$2 is not built"
  node "e2e/$1" "$server"
  status=$?
  [ "$status" = 77 ] && missing "$1 cannot run here (see above)"
  exit "$status"
}

case "$kind" in
  unit) exec node --test test/ ;;
  e2e) browser_test viewer.e2e.mjs index.html ;;
  ground) browser_test ground.e2e.mjs index.html ;;
  cesium) browser_test cesium.e2e.mjs cesium/index.html ;;
  tiles3d)
    [ -d node_modules/3d-tiles-renderer ] || missing "web/node_modules/3d-tiles-renderer is missing"
    exec node e2e/tiles3d-walk.mjs "$server" ;;
  *) echo "usage: run_web_test.sh unit|e2e|ground|cesium|tiles3d PLANET_SERVER" >&2; exit 2 ;;
esac
