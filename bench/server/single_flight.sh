#!/usr/bin/env bash
# 1,000 concurrent requests for one cold tile: the total work must stay <= 1.2x one generation.
#
#   bash bench/server/single_flight.sh         # N=1000 connections, glb and fpt at depth 8
#
# For each case, on a fresh planet-server (--threads 1 --workers 2, --no-prewarm, planet metadata
# warmed first):
#   single:     one cold request for tile A                  -> CPU time of one generation
#   cold burst: N concurrent requests for another cold tile B (burst.py)
#   warm burst: the same N requests again, now cached        -> CPU time of serving N replies
# Work is measured as planet_generations_total (from /metrics) and the server process's CPU time
# (utime + stime from /proc/PID/stat, and the scheduler's ns run time summed over its threads).
source "$(dirname "$0")/common.sh"
require_build

N="${N:-1000}"
CASES=("glb 8 CTRLCTRLCT CTRLCTRLCC" "fpt 8 CTRLCTRLCT CTRLCTRLCC" "glb 6 CTRLCTRLCT CTRLCTRLCC")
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

machine_facts
echo "N=$N concurrent connections, one request each; planet-server --threads 1 --workers $NCPU"
printf '%-4s %5s %-11s %11s %13s %12s %7s %6s  %s\n' fmt depth step generations 'cpu_ms(sched)' 'cpu_ms(stat)' misses hits burst
for c in "${CASES[@]}"; do
  read -r fmt depth tile_a tile_b <<<"$c"
  q=""; [ "$depth" != 6 ] && q="?depth=$depth"
  start_server all --threads 1 --workers "$NCPU" --no-prewarm --max-connections $((N + 64))
  curl -fs -o /dev/null "$SERVER/v1/planets/0"
  read -r g1 s1 t1 m1 h1 <<<"$(step curl -fs -o /dev/null "$SERVER/v1/planets/0/tiles/$tile_a.$fmt$q")"
  printf '%-4s %5s %-11s %11s %13s %12s %7s %6s\n' "$fmt" "$depth" single "$g1" "$s1" "$t1" "$m1" "$h1"
  read -r g2 s2 t2 m2 h2 <<<"$(step python3 "$BENCH_DIR/burst.py" 127.0.0.1 "$SERVER_PORT" "/v1/planets/0/tiles/$tile_b.$fmt$q" "$N")"
  printf '%-4s %5s %-11s %11s %13s %12s %7s %6s  %s\n' "$fmt" "$depth" "cold burst" "$g2" "$s2" "$t2" "$m2" "$h2" "$(cat "$BENCH_TMP/step.out")"
  read -r g3 s3 t3 m3 h3 <<<"$(step python3 "$BENCH_DIR/burst.py" 127.0.0.1 "$SERVER_PORT" "/v1/planets/0/tiles/$tile_b.$fmt$q" "$N")"
  printf '%-4s %5s %-11s %11s %13s %12s %7s %6s  %s\n' "$fmt" "$depth" "warm burst" "$g3" "$s3" "$t3" "$m3" "$h3" "$(cat "$BENCH_TMP/step.out")"
  stop_server
  awk -v g="$g2" -v s1="$s1" -v s2="$s2" -v s3="$s3" -v fmt="$fmt" -v depth="$depth" 'BEGIN {
    printf "%-4s %5s => generations for %d requests: %d (target <= 1.2); CPU cold burst / one generation: %.2fx; (cold burst - warm burst) / one generation: %.2fx (target <= 1.2)\n",
      fmt, depth, '"$N"', g, s2 / s1, (s2 - s3) / s1 }'
done
echo "(misses/hits: planet_cache_*_total deltas; a cold tile's first request counts 2 misses, each request"
echo " that joins the in-flight generation 1 miss, each later request 1 hit)"
