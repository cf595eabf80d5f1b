#!/usr/bin/env bash
# The game client over loopback (docs/benchmarks.md "Game client stream"): for each transport
# (stream, then per-tile HTTP with keep-alive), on a fresh planet-server:
#   1. cold flight   — the default fly path (30 s, 30 Hz) against a server that has no tiles yet
#   2. cached flight — the same flight again: every tile is in the server's cache
#   3. cold burst    — a still camera 0.002 radii above another place, --settle: how long the
#                      whole cut (~1,100 tiles and their frontier) takes to arrive from nothing
#   4. cached burst  — the same again
# Prints each run's summary line (planet-client fly's JSON). Build first (bash scripts/build.sh,
# or BUILD=build-client). SECONDS_FLIGHT shortens the flights.
#
#   bash bench/client/run.sh 2>&1 | tee client-bench.txt
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="$root/${BUILD:-build}/bin"
seconds="${SECONDS_FLIGHT:-30}"
workers="${WORKERS:-2}"
port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
url="http://127.0.0.1:$port"
burst="$(mktemp)"
trap 'rm -f "$burst"; [ -n "${pid:-}" ] && kill "$pid" 2>/dev/null || true' EXIT
# A still camera 0.002 radii up, away from the default flight, looking ~35° off the nadir.
echo "0  -0.702472 0.602119 0.387363  0.55 -0.25 -0.80" > "$burst"

start_server() {
  "$bin/planet-server" --port "$port" --workers "$workers" --log-level warn --no-prewarm &
  pid=$!
  for _ in $(seq 100); do curl -sf "$url/healthz" > /dev/null && return; sleep 0.1; done
  echo "planet-server did not start" >&2; exit 1
}
stop_server() { kill "$pid"; wait "$pid" 2>/dev/null || true; pid=; }

for transport in stream http; do
  start_server
  echo "### $transport: cold flight"
  "$bin/planet-client" fly --server "$url" --transport "$transport" --seconds "$seconds" --quiet
  echo "### $transport: cached flight"
  "$bin/planet-client" fly --server "$url" --transport "$transport" --seconds "$seconds" --quiet
  echo "### $transport: cold burst"
  "$bin/planet-client" fly --server "$url" --transport "$transport" --camera-path "$burst" \
    --seconds 0.05 --settle --quiet
  echo "### $transport: cached burst"
  "$bin/planet-client" fly --server "$url" --transport "$transport" --camera-path "$burst" \
    --seconds 0.05 --settle --quiet
  stop_server
done
