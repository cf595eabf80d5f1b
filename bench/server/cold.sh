#!/usr/bin/env bash
# Cold tiles: (1) the latency of one cold tile against the in-process generate + encode time of
# the same tile, (2) throughput over many distinct cold tiles with both cores busy.
#
#   bash bench/server/cold.sh
#   SAMPLES=16 DURATION=10 bash bench/server/cold.sh
#
# (1) Latency. planet-server (--threads 1 --workers 1) runs on CPU 0; curl, on CPU 1, asks for
# SAMPLES distinct level-10 tiles one after another on one kept-alive connection, each exactly
# once (so each is cold: the
# planet's metadata is warmed first, and one other tile of the same format and depth, so that
# neither the planet measurement nor the process's first-touch costs land on a sample). The
# reference is tile_time (bench/server/tile_time.cc, built here against BUILD_DIR's libraries):
# the same BuildTile + Encode of the same tiles on CPU 0, each tile once per pass as the server
# meets them, median of REPS passes (the server's gzip of fpt is lazy, off the request path, and
# curl asks for none: it is timed apart, in the gzip_ms column). Overhead = server latency / in-process time - 1; the issue's target is
# <= 15 %.
#
# (2) Throughput. planet-server with --workers 2 (one per core) and unpinned; wrk -t2 -c16 with
# cycle.lua, where every request is a different tile, for DURATION seconds. Reference: 2 cores /
# the in-process time per tile.
source "$(dirname "$0")/common.sh"
ensure_tools wrk
require_build

SAMPLES="${SAMPLES:-16}"
REPS="${REPS:-5}"
CASES=("fpt 6" "glb 6" "fpt 8" "glb 8")

# The sample tiles: level-10 nodes CTRLCTRL?? (16 of them), or more with a longer suffix.
sample_paths() {
  python3 - "$1" <<'PY'
import sys
n = int(sys.argv[1]); letters = "LTCR"; out = []
for i in range(n):
    suffix = "".join(letters[(i >> (2 * k)) & 3] for k in (2, 1, 0))  # 3 letters: up to 64 tiles
    out.append("CTRLCTR" + suffix)
print(" ".join(out))
PY
}
PATHS=($(sample_paths "$SAMPLES"))
WARM_PATH="RRRRRRRRRR"

TOOL="$BENCH_TMP/tile_time"
c++ -std=c++20 -O2 -DNDEBUG -I "$SOURCE_DIR/generator/include" -I "$SOURCE_DIR/proto/include" \
  "$BENCH_DIR/tile_time.cc" "$BUILD_DIR/proto/libplanet_proto.a" \
  "$BUILD_DIR/generator/libplanet_generator.a" -ldraco -lz -pthread -o "$TOOL"

machine_facts
echo
echo "== cold-tile latency: $SAMPLES distinct level-10 tiles per case, each requested once =="
echo "   (server on CPU 0 with --threads 1 --workers 1; curl on CPU 1; in-process: tile_time on CPU 0, median of $REPS)"
printf '%-4s %5s %7s %10s %10s %10s %10s %10s %10s\n' fmt depth bytes client_ms server_ms inproc_ms 'gzip_ms' overhead cached_ms
declare -A INPROC_MS
for c in "${CASES[@]}"; do
  read -r fmt depth <<<"$c"
  q="?depth=$depth"
  # In-process first (its own process), then the server.
  # glibc malloc: large blocks stay in the heap, and the heap is not trimmed, between tiles — the
  # state the long-running server's worker arena settles in (glibc raises both thresholds as it
  # frees large blocks). With the defaults, a short tile_time run pays page faults on fresh memory
  # every tile and its depth-8 glb takes ~2x as long (Draco's encoder allocates a lot), which
  # would flatter the server.
  MALLOC_MMAP_THRESHOLD_=1073741824 MALLOC_TRIM_THRESHOLD_=4294967296 \
    taskset -c 0 "$TOOL" "$fmt" "$depth" "$REPS" "${PATHS[@]}" >"$BENCH_TMP/inproc-$fmt-$depth.txt"
  SERVER_LOG_LEVEL=info start_server 0 --threads 1 --workers 1 --no-prewarm
  curl -fs -o /dev/null "$SERVER/v1/planets/0"
  curl -fs -o /dev/null "$SERVER/v1/planets/0/tiles/$WARM_PATH.$fmt$q"
  g0=$(metric planet_generations_total)
  # One curl, one keep-alive connection, the tiles one after another: first all cold, then the
  # same again (cached: the fixed cost of a request).
  urls=()
  for pass in cold warm; do
    for p in "${PATHS[@]}"; do urls+=(-o /dev/null "$SERVER/v1/planets/0/tiles/$p.$fmt$q"); done
  done
  taskset -c 1 curl -fs -w "%{url_effective} %{time_total} %{size_download} %{num_connects}\n" \
    "${urls[@]}" >"$BENCH_TMP/curl-$fmt-$depth.txt"
  g1=$(metric planet_generations_total)
  head -n "$SAMPLES" "$BENCH_TMP/curl-$fmt-$depth.txt" |
    sed 's|.*/tiles/\([LTCR]*\)\.[a-z]*[^ ]* |\1 |' >"$BENCH_TMP/server-$fmt-$depth.txt"
  tail -n "$SAMPLES" "$BENCH_TMP/curl-$fmt-$depth.txt" |
    sed 's|.*/tiles/\([LTCR]*\)\.[a-z]*[^ ]* |\1 |' >"$BENCH_TMP/warm-$fmt-$depth.txt"
  # The server's own time for each cold request (read to written), from its request log.
  grep -E "GET /v1/planets/0/tiles/($(IFS='|'; echo "${PATHS[*]}"))\.$fmt.* cache=miss" "$SERVER_LOG" |
    sed -E 's|.*/tiles/([LTCR]+)\.[^ ]* [0-9]+ [0-9]+B ([0-9]+)us.*|\1 \2|' >"$BENCH_TMP/log-$fmt-$depth.txt"
  stop_server
  [ $((g1 - g0)) -eq "$SAMPLES" ] || die "expected $SAMPLES generations, got $((g1 - g0))"
  # Median over the tiles of the server's latency, of the in-process time, and of their ratio.
  read -r bytes srv inp gz ratio warm inside <<<"$(python3 - "$BENCH_TMP/server-$fmt-$depth.txt" "$BENCH_TMP/inproc-$fmt-$depth.txt" "$BENCH_TMP/warm-$fmt-$depth.txt" "$BENCH_TMP/log-$fmt-$depth.txt" <<'PY'
import statistics, sys
srv = {l.split()[0]: (float(l.split()[1]) * 1000, int(l.split()[2])) for l in open(sys.argv[1])}
warm = [float(l.split()[1]) * 1000 for l in open(sys.argv[3])]
inside = [int(l.split()[1]) / 1000 for l in open(sys.argv[4])]
inp = {}
for l in open(sys.argv[2]):
    if l.startswith("#"): continue
    f = l.split(); inp[f[0]] = (float(f[4]), float(f[3]), int(f[5]))
ratios = [srv[p][0] / inp[p][0] for p in srv]
print(int(statistics.median(b for _, b in srv.values())),
      "%.3f" % statistics.median(s for s, _ in srv.values()),
      "%.3f" % statistics.median(t for t, _, _ in inp.values()),
      "%.3f" % statistics.median(g for _, g, _ in inp.values()),
      "%.3f" % statistics.median(ratios), "%.3f" % statistics.median(warm),
      "%.3f" % statistics.median(inside))
PY
)"
  INPROC_MS["$fmt $depth"]=$inp
  printf '%-4s %5s %7s %10s %10s %10s %10s %9.1f%% %10s\n' "$fmt" "$depth" "$bytes" "$srv" "$inside" "$inp" "($gz)" \
    "$(awk -v r="$ratio" 'BEGIN { print (r - 1) * 100 }')" "$warm"
done
echo "   (client_ms: curl's time_total of the cold request on a kept-alive connection; server_ms: the"
echo "    server's own read-to-written time from its log; overhead: median over the tiles of"
echo "    client_ms / inproc_ms - 1, target <= 15 %; cached_ms: client_ms of the same requests again,"
echo "    answered from the cache: the fixed cost of one request; all medians over the tiles)"

echo
echo "== cold-tile throughput: every request a different tile, both cores busy =="
echo "   (planet-server --threads 1 --workers $NCPU unpinned; wrk -t2 -c16 -d${DURATION}s -s cycle.lua)"
printf '%-4s %5s %10s %10s %11s %10s %12s %12s %10s\n' fmt depth 'req/s' 'p99_ms' generations errors 'server_cpu%' 'ideal_req/s' efficiency
for c in "${CASES[@]}"; do
  read -r fmt depth <<<"$c"
  start_server all --threads 1 --workers "$NCPU" --no-prewarm
  curl -fs -o /dev/null "$SERVER/v1/planets/0"
  g0=$(metric planet_generations_total)
  c0=$(cpu_ms_sched "$SERVER_PID")
  t0=$(date +%s.%N)
  read -r rps p99 p50 err <<<"$(FORMAT=$fmt DEPTH=$depth LEVEL=10 WRK_THREADS=2 WRK_CONNECTIONS=16 \
    WRK_CPUS=all wrk_run "$SERVER" -s "$BENCH_DIR/cycle.lua" 2>/dev/null)"
  t1=$(date +%s.%N)
  c1=$(cpu_ms_sched "$SERVER_PID")
  g1=$(metric planet_generations_total)
  stop_server
  awk -v rps="$rps" -v p99="$p99" -v g=$((g1 - g0)) -v err="$err" -v c0="$c0" -v c1="$c1" \
    -v t0="$t0" -v t1="$t1" -v inp="${INPROC_MS["$fmt $depth"]}" -v n="$NCPU" \
    -v fmt="$fmt" -v depth="$depth" 'BEGIN {
      cpu = c1 - c0; wall = t1 - t0; ideal = n * 1000 / inp
      printf "%-4s %5s %10s %10s %11d %10d %11.0f%% %12.0f %9.0f%%\n", fmt, depth, rps, p99, g, err,
        cpu / (wall * 1000) * 100, ideal, rps / ideal * 100 }'
done
echo "   (ideal: $NCPU cores / in-process time per tile from the latency table; server_cpu%: the"
echo "    server's CPU time over the run's wall time, 200 % = both cores; wrk uses the rest)"
