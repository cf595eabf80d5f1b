#!/usr/bin/env bash
# 1,000 concurrent requests for one cold tile: the total work must stay <= 1.2x one generation.
#
#   bash bench/server/single_flight.sh         # N=1000 connections; glb and fpt at depth 8, glb 6
#
# For each case, on a fresh planet-server (--threads 1 --workers 2, --no-prewarm, the planet's
# metadata warmed first), three different cold tiles of the same format and depth:
#   single:       one GET for tile A                          -> the work of one generation
#   HEAD burst:   N concurrent HEADs for cold tile B           -> generation + N small replies
#   warm HEAD:    the same N HEADs again, now cached           -> N connections and small replies
#   GET burst:    N concurrent GETs for cold tile C (burst.py) -> generation + N full replies
#   warm GET:     the same N GETs again, now cached            -> N full replies alone
# Work = planet_generations_total (from /metrics) and the server process's CPU time: the
# scheduler's run time summed over its threads (/proc/PID/task/*/schedstat, ns) and utime + stime
# of /proc/PID/stat (10 ms ticks). N full replies of a depth-8 glb are 320 MB through loopback:
# that writing costs more CPU than the generation, so the GET figures are given with the warm
# burst's cost subtracted as well.
source "$(dirname "$0")/common.sh"
require_build

N="${N:-1000}"
CASES=("glb 8" "fpt 8" "glb 6")
ulimit -n 8192 2>/dev/null || true
[ "$(ulimit -n)" -gt $((N + 64)) ] || die "ulimit -n $(ulimit -n) is too small for N=$N"

# step ACTION...: runs ACTION, prints "generations cpu_sched_ms cpu_stat_ms misses hits" deltas.
step() {
  local g0 m0 h0 s0 t0 g1 m1 h1 s1 t1
  g0=$(metric planet_generations_total); m0=$(metric planet_cache_misses_total)
  h0=$(metric planet_cache_hits_total)
  s0=$(cpu_ms_sched "$SERVER_PID"); t0=$(cpu_ms_stat "$SERVER_PID")
  "$@" >"$BENCH_TMP/step.out"
  s1=$(cpu_ms_sched "$SERVER_PID"); t1=$(cpu_ms_stat "$SERVER_PID")
  g1=$(metric planet_generations_total); m1=$(metric planet_cache_misses_total)
  h1=$(metric planet_cache_hits_total)
  awk -v a="$s0" -v b="$s1" 'BEGIN { printf "%d %.1f %d %d %d\n", '"$((g1 - g0))"', b - a, '"$((t1 - t0))"', '"$((m1 - m0))"', '"$((h1 - h0))"' }'
}

row() {  # row FMT DEPTH STEP "generations sched stat misses hits" [burst json]
  local g s t m h
  read -r g s t m h <<<"$4"
  printf '%-4s %5s %-10s %11s %13s %12s %7s %6s  %s\n' "$1" "$2" "$3" "$g" "$s" "$t" "$m" "$h" "${5:-}"
}

machine_facts
echo "N=$N concurrent connections, one request each; planet-server --threads 1 --workers $NCPU"
printf '%-4s %5s %-10s %11s %13s %12s %7s %6s  %s\n' fmt depth step generations 'cpu_ms(sched)' 'cpu_ms(stat)' misses hits 'burst.py'
for c in "${CASES[@]}"; do
  read -r fmt depth <<<"$c"
  q="?depth=$depth"
  tile() { echo "/v1/planets/0/tiles/$1.$fmt$q"; }
  start_server all --threads 1 --workers "$NCPU" --no-prewarm --max-connections $((N + 64))
  curl -fs -o /dev/null "$SERVER/v1/planets/0"
  single=$(step curl -fs -o /dev/null "$SERVER$(tile CTRLCTRLCT)")
  row "$fmt" "$depth" single "$single"
  head=$(step python3 "$BENCH_DIR/burst.py" 127.0.0.1 "$SERVER_PORT" "$(tile CTRLCTRLCC)" "$N" HEAD)
  row "$fmt" "$depth" "HEAD burst" "$head" "$(cat "$BENCH_TMP/step.out")"
  whead=$(step python3 "$BENCH_DIR/burst.py" 127.0.0.1 "$SERVER_PORT" "$(tile CTRLCTRLCC)" "$N" HEAD)
  row "$fmt" "$depth" "warm HEAD" "$whead" "$(cat "$BENCH_TMP/step.out")"
  cold=$(step python3 "$BENCH_DIR/burst.py" 127.0.0.1 "$SERVER_PORT" "$(tile CTRLCTRLCL)" "$N")
  row "$fmt" "$depth" "GET burst" "$cold" "$(cat "$BENCH_TMP/step.out")"
  warm=$(step python3 "$BENCH_DIR/burst.py" 127.0.0.1 "$SERVER_PORT" "$(tile CTRLCTRLCL)" "$N")
  row "$fmt" "$depth" "warm GET" "$warm" "$(cat "$BENCH_TMP/step.out")"
  stop_server
  awk -v one="$(echo "$single" | cut -d' ' -f2)" -v head="$(echo "$head" | cut -d' ' -f2)" \
    -v whead="$(echo "$whead" | cut -d' ' -f2)" \
    -v cold="$(echo "$cold" | cut -d' ' -f2)" -v warm="$(echo "$warm" | cut -d' ' -f2)" \
    -v gh="$(echo "$head" | cut -d' ' -f1)" -v gc="$(echo "$cold" | cut -d' ' -f1)" \
    -v fmt="$fmt" -v depth="$depth" -v n="$N" 'BEGIN {
    printf "%-4s %5s => generations per %d requests: HEAD %d, GET %d (target: 1); CPU / one generation: HEAD burst %.2fx, HEAD burst - warm HEAD %.2fx, GET burst %.2fx, GET burst - warm GET %.2fx (target <= 1.2)\n",
      fmt, depth, n, gh, gc, head / one, (head - whead) / one, cold / one, (cold - warm) / one }'
done
echo "(misses/hits: planet_cache_*_total deltas: requests that joined the generation count as misses,"
echo " requests that came after it as hits)"
