#!/usr/bin/env bash
# Whether the server's two I/O threads keep to a core each: both servers, their clients and all
# on both cores (as cached.sh's MODE=shared: planet-server --threads 2, 2 nginx workers, wrk -t2
# -c64), and while each run lasts, every 50 ms, the CPU that each of the server's two busiest
# threads (nginx: its two workers) is on. A share of samples with both on one CPU means they
# took turns on it while the other core ran the client alone. Also per run: requests/s, the
# latency percentiles (wrk -s with a done() that prints them) and, where perf is installed, the
# server's futex calls per second (lock waits and wake-ups between its threads).
# docs/benchmarks.md, "One waiting line per I/O thread", has the figures.
#
#   bash bench/server/colocation.sh                       # glb depth 6, 6 rounds of 4 s
#   TILE="fpt 8" REPEAT=8 BEFORE_BIN=/tmp/planet-server-old bash bench/server/colocation.sh
#
# BEFORE_BIN: another planet-server binary, measured in the same rounds. COLOCATION_NGINX: the
# nginx configuration (nginx_directives; default no-sendfile, the fastest for glb 6).
duration="${DURATION:-4}"  # before common.sh, whose default is 10
source "$(dirname "$0")/common.sh"
ensure_tools wrk nginx
require_build
read -r fmt depth <<<"${TILE:-glb 6}"
REPEAT="${REPEAT:-6}"
DURATION="$duration"
tile_path="${TILE_PATH:-CTRLCTRLCT}"
target="/v1/planets/0/tiles/$tile_path.$fmt?depth=$depth"

declare -A url pid
start_planet_servers all 2 "$target"
www="$BENCH_TMP/www"
variant="${COLOCATION_NGINX:-no-sendfile}"
NGINX_VARIANT="$variant" start_nginx all 2 "$www"
url[nginx]="$NGINX/tile.$fmt"
pid[nginx]=$NGINX_PID
names+=(nginx)
cat >"$BENCH_TMP/percentiles.lua" <<'LUA'
done = function(summary, latency, requests)
  local out = string.format("%.0f", summary.requests / (summary.duration / 1e6))
  for _, p in ipairs({50, 90, 99, 99.9}) do
    out = out .. string.format(" %.2f", latency:percentile(p) / 1000)
  end
  io.write(out .. "\n")
end
LUA

# The two threads that do the serving: nginx's workers, or planet's two busiest threads.
serving_threads() {  # NAME PID
  if [ "$1" = nginx ]; then
    for worker in $(pgrep -P "$2"); do echo "$worker/task/$worker"; done
    return
  fi
  for task in /proc/"$2"/task/*; do
    echo "$(cut -d' ' -f1 "$task/schedstat") $2/task/${task##*/}"
  done | sort -rn | head -2 | cut -d' ' -f2
}

machine_facts
echo "tile: $tile_path $fmt depth $depth ($(stat -c %s "$www/tile.$fmt") bytes); wrk -t2 -c64 -d${DURATION}s; nginx $variant: $(nginx_directives "$variant" | tr '\n' ' ')"
command -v perf >/dev/null || echo "(perf is not installed: no futex counts)"
printf '%-6s %-8s %9s %7s %7s %7s %7s %13s %9s\n' round server 'req/s' 'p50 ms' 'p90 ms' \
  'p99 ms' 'p99.9' 'one CPU' 'futex/s'
for round in $(seq "$REPEAT"); do
  for ((k = 0; k < ${#names[@]}; ++k)); do
    name="${names[$(((k + round - 1) % ${#names[@]}))]}"
    u="${url[$name]}"
    cmp -s "$www/tile.$fmt" <(curl -fs "$u") || die "$name serves other bytes"
    wrk -t2 -c64 -d1s "$u" >/dev/null 2>&1  # warm-up: the busiest threads are the I/O ones
    read -r -a threads <<<"$(serving_threads "$name" "${pid[$name]}" | tr '\n' ' ')"
    [ "${#threads[@]}" -eq 2 ] || die "$name: not two serving threads"
    wrk -t2 -c64 -d"${DURATION}s" -s "$BENCH_TMP/percentiles.lua" "$u" >"$BENCH_TMP/wrk.out" &
    wrk_pid=$!
    perf_pid=""
    if command -v perf >/dev/null; then
      perf stat -x, -o "$BENCH_TMP/futex.csv" -e syscalls:sys_enter_futex -p "${pid[$name]}" \
        -- sleep 2 >/dev/null 2>&1 &
      perf_pid=$!
    fi
    same=0 samples=0
    while kill -0 "$wrk_pid" 2>/dev/null; do
      a="$(cut -d' ' -f39 "/proc/${threads[0]}/stat" 2>/dev/null || true)"
      b="$(cut -d' ' -f39 "/proc/${threads[1]}/stat" 2>/dev/null || true)"
      if [ -n "$a" ] && [ -n "$b" ]; then
        samples=$((samples + 1))
        [ "$a" = "$b" ] && same=$((same + 1))
      fi
      sleep 0.05
    done
    wait "$wrk_pid"
    futex="-"
    if [ -n "$perf_pid" ]; then
      wait "$perf_pid" || true
      futex="$(awk -F, '/sys_enter_futex/ { printf "%.0f", $1 / 2 }' "$BENCH_TMP/futex.csv")"
    fi
    read -r rps p50 p90 p99 p999 < <(tail -1 "$BENCH_TMP/wrk.out")
    printf '%-6s %-8s %9s %7s %7s %7s %7s %13s %9s\n' "$round" "$name" "$rps" "$p50" "$p90" \
      "$p99" "$p999" "$same/$samples" "${futex:--}"
  done
done
