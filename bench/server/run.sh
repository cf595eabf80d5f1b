#!/usr/bin/env bash
# All server benchmarks in one go (docs/benchmarks.md "Server"): cached tiles against nginx (both
# modes), cold tiles, 1,000 concurrent requests for one cold tile. About 12 minutes at the default
# DURATION=10. Build first (bash scripts/build.sh); wrk and nginx are apt-get installed if missing.
#
#   bash bench/server/run.sh 2>&1 | tee server-bench.txt
set -euo pipefail
here="$(dirname "$0")"
echo "### cached tiles, pinned"; MODE=pinned bash "$here/cached.sh"
echo; echo "### cached tiles, shared"; MODE=shared bash "$here/cached.sh"
echo; echo "### cold tiles"; bash "$here/cold.sh"
echo; echo "### single flight"; bash "$here/single_flight.sh"
