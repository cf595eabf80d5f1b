#!/usr/bin/env bash
# The main job: install, build, and start planet-server on http://127.0.0.1:8080/ with the
# default planet (the paper's Fig. 9: seed 0, roughness 0.65, variance 0.1, 71.113 % water)
# warmed up. Extra arguments go to planet-server (see build/bin/planet-server --help), e.g.
#   bash scripts/run.sh --port 9000
# Ctrl-C (SIGINT) or SIGTERM drains in-flight requests and exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
args=(--address 127.0.0.1 --port 8080)
if [ -d web/dist ]; then args+=(--web-root web/dist); fi
echo "run: starting planet-server; open http://127.0.0.1:8080/ (or the port you passed)"
exec build/bin/planet-server "${args[@]}" "$@"
