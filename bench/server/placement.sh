#!/usr/bin/env bash
# Where the CPU time of a large cached reply lands on loopback: each server on CPU 0 with one
# thread (planet-server --threads 1, one nginx worker), wrk -t1 -c64 on CPU 1 ("apart") or on
# CPU 0 with the server ("together"); per round the server's requests/s, its CPU per request and
# wrk's. On loopback the receiver's TCP work runs in the sender's softirq or in the receiver's
# read, whichever holds the socket when a segment arrives, so a server's "CPU per request" is
# partly its client's. docs/benchmarks.md, "Where a large reply's CPU lands", has the figures.
#
#   bash bench/server/placement.sh                   # glb depth 8, 3 rounds of 10 s
#   TILE="fpt 8" REPEAT=5 BEFORE_BIN=/tmp/planet-server-copy bash bench/server/placement.sh
#
# BEFORE_BIN: another planet-server binary (a throwaway variant) measured in the same rounds.
# PLACEMENT_NGINX: the nginx configurations (nginx_directives), default "sendfile-nopush
# no-sendfile": by reference and copied.
source "$(dirname "$0")/common.sh"
ensure_tools wrk nginx
require_build
read -r fmt depth <<<"${TILE:-glb 8}"
REPEAT="${REPEAT:-3}"
read -r -a variants <<<"${PLACEMENT_NGINX:-sendfile-nopush no-sendfile}"
tile_path="${TILE_PATH:-CTRLCTRLCT}"
target="/v1/planets/0/tiles/$tile_path.$fmt?depth=$depth"

declare -A url pid
start_planet_servers 0 1 "$target"
www="$BENCH_TMP/www"
for variant in "${variants[@]}"; do
  NGINX_VARIANT="$variant" start_nginx 0 1 "$www"
  url[nginx:$variant]="$NGINX/tile.$fmt"
  # The worker does the serving: its CPU is what counts (the master only waits).
  for _ in $(seq 50); do
    worker="$(pgrep -P "$NGINX_PID" | head -1)"
    [ -n "$worker" ] && break
    sleep 0.1
  done
  [ -n "$worker" ] || die "nginx $variant has no worker"
  pid[nginx:$variant]=$worker
  names+=("nginx:$variant")
done

machine_facts
echo "tile: $tile_path $fmt depth $depth ($(stat -c %s "$www/tile.$fmt") bytes); wrk -t1 -c64 -d${DURATION}s"
printf '%-6s %-9s %-24s %9s %14s %11s\n' round wrk server 'req/s' 'server us/req' 'wrk us/req'
for round in $(seq "$REPEAT"); do
  for placement in apart together; do
    wrk_cpu=1
    [ "$placement" = together ] && wrk_cpu=0
    for name in "${names[@]}"; do
      u="${url[$name]}"
      cmp -s "$www/tile.$fmt" <(curl -fs "$u") || die "$name serves other bytes"
      WRK_CPUS=$wrk_cpu DURATION=1 wrk_run "$u" >/dev/null  # warm the connections' buffers
      before_ms=$(cpu_ms_stat "${pid[$name]}")
      read -r rps _ _ errors < <(WRK_CPUS=$wrk_cpu wrk_run "$u")
      after_ms=$(cpu_ms_stat "${pid[$name]}")
      [ "$errors" -eq 0 ] || die "$name: $errors errors"
      printf '%-6s %-9s %-24s %9.0f %14.1f %11.1f\n' "$round" "$placement" "$name" "$rps" \
        "$(awk -v c=$((after_ms - before_ms)) -v r="$rps" -v d="$DURATION" \
          'BEGIN { print c * 1000 / (r * d) }')" \
        "$(awk -v p="$(cat "$BENCH_TMP/wrk_cpu")" -v r="$rps" 'BEGIN { print p / 100 * 1e6 / r }')"
    done
  done
done
