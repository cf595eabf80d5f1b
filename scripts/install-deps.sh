#!/usr/bin/env bash
# Installs the Debian and npm packages the project builds, tests and runs with. Used by the README's
# quick start, .ci/run (through scripts/test.sh) and the Dockerfile. Idempotent: it calls apt only
# when a package is missing, and npm only when web/'s lock file is newer than its install.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libpng-dev libcli11-dev nlohmann-json3-dev
  libdraco-dev libeigen3-dev zlib1g-dev
  libboost-dev libspdlog-dev libfmt-dev
  python3 curl
  chromium
  nginx
  clang libclang-rt-14-dev
)
# curl: the README's and docs/api.md's examples use it, and the documentation test runs them.
# clang and its runtimes: the sanitizer builds and the fuzz targets (scripts/sanitize.sh, fuzz.sh).
# chromium: the viewer's end-to-end test and benchmark run it headless (web/e2e, web/bench).
# nginx: the fleet's caching proxy (deploy/fleet.sh, tests/deploy) and the server benchmarks' peer.
# Node.js and npm run the JavaScript decoders' tests and the glTF validator. The machines here
# come with a newer Node.js than Debian's; Debian's packages are the fallback.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
else
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# npm packages of web/ (three.js, the Draco decoder, the glTF validator, CesiumJS and
# 3d-tiles-renderer for the 3D Tiles pages and tests), pinned by its lock file.
here="$(cd "$(dirname "$0")/.." && pwd)"
if [ ! -d "$here/web/node_modules" ] || [ "$here/web/package-lock.json" -nt "$here/web/node_modules" ]; then
  echo "install-deps: npm ci in web/"
  (cd "$here/web" && npm ci --no-audit --no-fund)
  touch "$here/web/node_modules"
fi

# The Kubernetes manifests' schema validator (deploy/kubernetes: kubernetes-models, yaml).
if [ -f "$here/deploy/kubernetes/package-lock.json" ] &&
   { [ ! -d "$here/deploy/kubernetes/node_modules" ] ||
     [ "$here/deploy/kubernetes/package-lock.json" -nt "$here/deploy/kubernetes/node_modules" ]; }; then
  echo "install-deps: npm ci in deploy/kubernetes/"
  (cd "$here/deploy/kubernetes" && npm ci --no-audit --no-fund)
  touch "$here/deploy/kubernetes/node_modules"
fi

# The viewer's and the CesiumJS page's bundle, web/dist (Vite; planet-server --web-root web/dist
# serves them at / and /cesium/), rebuilt when a source is newer than it or a page is missing.
# Skipped where web/'s sources are not there yet (the Dockerfile's dependency layer has only the
# lock file).
web_sources=("$here/web/index.html" "$here/web/src" "$here/web/cesium" "$here/web/vite.config.js"
             "$here/web/package-lock.json")
if [ -f "$here/web/index.html" ]; then
  if [ ! -f "$here/web/dist/index.html" ] || [ ! -f "$here/web/dist/cesium/index.html" ] ||
     [ -n "$(find "${web_sources[@]}" -newer "$here/web/dist/index.html" -print -quit)" ]; then
    echo "install-deps: building the viewer and the CesiumJS page into web/dist"
    (cd "$here/web" && npm run build --silent)
  fi
fi
