#!/usr/bin/env bash
# What wrk pays to copy a reply's body out of the socket, by where the body lies in its pages:
# nginx (NGINX_VARIANT, default sendfile-nopush) serving one tile with an `X-Pad` header of each
# length in PADS, which moves its body within the reply, and planet-server serving the same.
# Pinned: the server on CPU 0, wrk (-t1 -c64) on CPU 1, and `perf record` on CPU 1 while wrk
# runs; prints per run the reply's head bytes, req/s and wrk's `_copy_to_iter` time per reply
# (cpu-clock samples, so also on a VM without hardware counters). docs/benchmarks.md, "Bodies
# aligned with their reply", has the figures.
#
#   bash bench/server/wrk_copy.sh                    # glb depth 8, PADS="0 7 60 327", 2 rounds
#   TILE="fpt 8" PADS="0 327" REPEAT=3 DURATION=6 bash bench/server/wrk_copy.sh
#
# The pad's header line is PAD + 9 bytes ("X-Pad: ", the value, CRLF); PAD 0 adds none.
source "$(dirname "$0")/common.sh"
ensure_tools wrk nginx
require_build
command -v perf >/dev/null || die "perf is needed: apt-get install linux-perf"
read -r fmt depth <<<"${TILE:-glb 8}"
read -r -a pads <<<"${PADS:-0 7 60 327}"
REPEAT="${REPEAT:-2}"
DURATION="${DURATION:-6}"
[ "$DURATION" -ge 3 ] || die "DURATION must be at least 3 s (perf records for DURATION - 2 s)"
tile_path="${TILE_PATH:-CTRLCTRLCT}"

start_server 0 --threads 1 --workers 1 --no-prewarm
declare -A url
url[planet]="$SERVER/v1/planets/0/tiles/$tile_path.$fmt?depth=$depth"
www="$BENCH_TMP/www"
mkdir -p "$www"
curl -fs -o "$www/tile.$fmt" "${url[planet]}"
chmod -R a+rX "$www"
names=(planet)
for pad in "${pads[@]}"; do
  [[ "$pad" =~ ^[0-9]+$ ]] || die "PADS are byte counts"
  extra=""
  [ "$pad" -gt 0 ] && extra="add_header X-Pad $(head -c "$pad" /dev/zero | tr '\0' a);"
  NGINX_VARIANT="${NGINX_VARIANT:-sendfile-nopush}" NGINX_EXTRA="$extra" start_nginx 0 1 "$www"
  url[pad$pad]="$NGINX/tile.$fmt"
  names+=("pad$pad")
done

machine_facts
echo "tile: $tile_path $fmt depth $depth ($(stat -c %s "$www/tile.$fmt") bytes); nginx ${NGINX_VARIANT:-sendfile-nopush}: $(nginx_directives "${NGINX_VARIANT:-sendfile-nopush}" | tr '\n' ' ')"
printf '%-6s %-8s %10s %10s %18s\n' round server head_bytes 'req/s' 'wrk copy us/reply'
for round in $(seq "$REPEAT"); do
  for name in "${names[@]}"; do
    u="${url[$name]}"
    cmp -s "$www/tile.$fmt" <(curl -fs "$u") || die "$name serves other bytes"
    head_bytes=$(curl -fs -D - -o /dev/null "$u" | wc -c)
    taskset -c 1 wrk -t1 -c64 -d1s "$u" >/dev/null
    taskset -c 1 wrk -t1 -c64 -d"${DURATION}s" "$u" >"$BENCH_TMP/wrk.txt" &
    wrk_pid=$!
    sleep 1
    perf record -q -F 1999 -C 1 -o "$BENCH_TMP/perf.data" -- sleep $((DURATION - 2)) >/dev/null 2>&1
    wait "$wrk_pid"
    rps=$(awk '/Requests\/sec/ { print $2 }' "$BENCH_TMP/wrk.txt")
    # Samples are 1/1999 s each: the symbol's share of them over the recorded seconds, per reply.
    copy_us=$(perf report -q -i "$BENCH_TMP/perf.data" --sort sym --stdio 2>/dev/null |
      awk -v r="$rps" '$NF == "_copy_to_iter" { sub("%", "", $1); printf "%.2f", $1 / 100 * 1e6 / r }')
    printf '%-6s %-8s %10s %10.0f %18s\n' "$round" "$name" "$head_bytes" "$rps" "${copy_us:-?}"
  done
done
