#!/usr/bin/env bash
# Cached tiles: planet-server against nginx serving the same bytes as static files, side by side
# in one run. wrk, 64 keep-alive connections, DURATION seconds (default 10) per run, --latency for
# the p99. Tiles: CTRLCTRLCT (level 10) as fpt and glb at depth 6 and 8. Each run also reports
# wrk's own CPU use: a run where wrk's core is full measures the client, not the server.
#
#   bash bench/server/cached.sh            # MODE=pinned (default): the server under test on CPU 0,
#                                          #   wrk on CPU 1 (one I/O thread, one nginx worker)
#   MODE=shared bash bench/server/cached.sh  # no pinning: server --threads 2, 2 nginx workers,
#                                          #   wrk -t2, all on the same cores
#   REPEAT=3 ...                           # rounds, interleaving the servers
#   NGINX_VARIANTS_CMP="tuned plain" ...   # nginx configurations compared (common.sh
#                                          #   nginx_directives; default: the three fastest found
#                                          #   by bench/server/nginx_best.sh)
#   SELECT_ROUNDS=3 ...                    # rounds of those configurations alone first (default
#                                          #   3); each tile's best (highest median req/s) is then
#                                          #   the one nginx of the REPEAT measured rounds. 0: all
#                                          #   configurations run in every measured round instead
#   BEFORE_BIN=/path/planet-server ...     # an earlier planet-server, measured in the same rounds
#   BENCH_TILES="glb 8,fpt 8" ...          # only these tiles (format and depth)
#   NGINX_TMPFS_VARIANTS="tuned" ...       # these nginx configurations also serve the same files
#                                          #   from tmpfs (/dev/shm: shmem pages, as planet's send
#                                          #   memory), as "tmpfs-nginx:VARIANT", not counted as
#                                          #   nginx's best
#
# The target (issue 15): requests/s and p99 of planet-server at least 1.0x nginx's at its best.
#
# Why a selection phase: each run here varies by 10-30 % with the VM's other load. Taking as
# nginx's figure the best of several configurations measured in the same rounds as planet takes
# the best of several noisy draws against planet's one; when the configurations are within the
# noise of each other (most tiles: see docs/benchmarks.md), that alone puts nginx ahead by a few
# per cent. So nginx's best configuration for each tile is chosen on rounds of its own, and
# measured again, fresh, in the rounds that compare: the comparison draws once for each side.
#
# Prints the selection rounds (prefixed "select") and each tile's chosen configuration, every
# measured run, then per tile the medians over the rounds of each server's req/s, p99 and CPU per
# request: first the median of the per-round ratios (each against the fastest nginx of that round,
# which after a selection is the one chosen), then the ratios of the medians (nginx p99 / planet
# p99 for the p99 ratio).
source "$(dirname "$0")/common.sh"
cached_bench_setup
# nginx at its best: every variant of NGINX_VARIANTS_CMP runs (one nginx each, started side by
# side); SELECT_ROUNDS rounds of them alone choose each tile's best (above).
read -r -a cmp_variants <<<"${NGINX_VARIANTS_CMP:-${NGINX_VARIANT:-sendfile-nopush tuned no-sendfile}}"
SELECT_ROUNDS="${SELECT_ROUNDS:-3}"
[[ "$SELECT_ROUNDS" =~ ^[0-9]+$ ]] || die "SELECT_ROUNDS must be a whole number of rounds"
[ "${#cmp_variants[@]}" -gt 1 ] || SELECT_ROUNDS=0  # one configuration: nothing to choose

www="$BENCH_TMP/www"
mkdir -p "$www"
# BEFORE_BIN: another planet-server binary (an earlier revision) measured in the same rounds.
declare -A server_url server_pid
servers=(planet)
if [ -n "${BEFORE_BIN:-}" ]; then
  [ -x "$BEFORE_BIN" ] || die "BEFORE_BIN $BEFORE_BIN is not an executable"
  servers=(before planet)
fi
for name in "${servers[@]}"; do
  bin="$SERVER_BIN"
  [ "$name" = before ] && bin="$BEFORE_BIN"
  SERVER_BIN="$bin" start_server "$SRV_CPUS" --threads "$IO_THREADS" --workers 1 --no-prewarm
  server_url[$name]="$SERVER"; server_pid[$name]="$SERVER_PID"
  for t in "${TILES[@]}"; do
    read -r fmt depth <<<"$t"
    curl -fs -o "$www/$name-$TILE_PATH-d$depth.$fmt" "$SERVER/v1/planets/0/tiles/$TILE_PATH.$fmt?depth=$depth"
  done
done
for t in "${TILES[@]}"; do
  read -r fmt depth <<<"$t"
  mv "$www/planet-$TILE_PATH-d$depth.$fmt" "$www/$TILE_PATH-d$depth.$fmt"
  if [ -n "${BEFORE_BIN:-}" ]; then
    cmp -s "$www/before-$TILE_PATH-d$depth.$fmt" "$www/$TILE_PATH-d$depth.$fmt" ||
      die "BEFORE_BIN serves other bytes for $fmt depth $depth"
    rm "$www/before-$TILE_PATH-d$depth.$fmt"
  fi
done
chmod -R a+rX "$www"
declare -A nginx_url nginx_pid
for variant in "${cmp_variants[@]}"; do
  NGINX_VARIANT="$variant" start_nginx "$SRV_CPUS" "$NGINX_WORKERS" "$www"
  nginx_url[nginx:$variant]="$NGINX"; nginx_pid[nginx:$variant]="$NGINX_PID"
done
read -r -a tmpfs_variants <<<"${NGINX_TMPFS_VARIANTS:-}"
if [ "${#tmpfs_variants[@]}" -gt 0 ]; then
  tmpfs_www="$(mktemp -d /dev/shm/planet-bench-www.XXXXXX)"
  trap 'cleanup; rm -rf "$tmpfs_www"' EXIT
  cp "$www"/* "$tmpfs_www/"
  chmod -R a+rX "$tmpfs_www"
fi
for variant in "${tmpfs_variants[@]}"; do
  NGINX_VARIANT="$variant" start_nginx "$SRV_CPUS" "$NGINX_WORKERS" "$tmpfs_www"
  nginx_url[tmpfs-nginx:$variant]="$NGINX"; nginx_pid[tmpfs-nginx:$variant]="$NGINX_PID"
done

machine_facts
echo "mode: $MODE (server/nginx CPUs: $SRV_CPUS, wrk CPUs: $WRK_CPUS, wrk -t$WRK_THREADS -c64 -d${DURATION}s, planet-server --threads $IO_THREADS, nginx worker_processes $NGINX_WORKERS)"
[ -n "${BEFORE_BIN:-}" ] && echo "before: $BEFORE_BIN"
for variant in "${cmp_variants[@]}"; do
  echo "nginx $variant: $(nginx_directives "$variant" | tr '\n' ' ')"
done
[ "${#tmpfs_variants[@]}" -gt 0 ] && echo "tmpfs-nginx: ${tmpfs_variants[*]}, the same files from $tmpfs_www"
# CPU time per request (the server's or nginx's processes, from schedstat): less sensitive than
# requests/s to other load on the machine, which takes turns on the same core.
process_cpu_ms() {  # PID: the process and its children (nginx's workers)
  local total=0 p
  for p in "$1" $(pgrep -P "$1"); do
    total=$(awk -v a="$total" -v b="$(cpu_ms_sched "$p")" 'BEGIN { print a + b }')
  done
  echo "$total"
}
us_per_request() {  # CPU_MS_BEFORE CPU_MS_AFTER REQ_PER_S
  awk -v a="$1" -v b="$2" -v r="$3" -v d="$DURATION" 'BEGIN { printf "%.1f", (b - a) * 1000 / (r * d) }'
}
measure() {  # NAME PID URL: one warm-up and one measured run; prints the row, sets rps p99 us wrk_cpu
  local name="$1" pid="$2" url="$3" c0 c1 p50 err
  DURATION=1 wrk_run "$url" >/dev/null
  c0=$(process_cpu_ms "$pid")
  read -r rps p99 p50 err <<<"$(wrk_run "$url")"
  c1=$(process_cpu_ms "$pid")
  us=$(us_per_request "$c0" "$c1" "$rps")
  wrk_cpu=$(cat "$BENCH_TMP/wrk_cpu")
  printf '%-6s %5s %9s %-22s %10s %9s %9s %6s %8s %8s\n' "$fmt" "$depth" "$bytes" "$name" "$rps" "$p99" "$p50" "$err" "$us" "$wrk_cpu"
}
# One run of one contender on the current tile (fmt, depth, file, bytes); appends it to $1.
run_contender() {  # RESULTS ROUND NAME
  local name="$3"
  if [ -n "${nginx_url[$name]:-}" ]; then
    # Same bytes (wrk sends no Accept-Encoding, so fpt comes unzipped from all).
    cmp -s "$www/$file" <(curl -fs "${nginx_url[$name]}/$file") || die "$name serves other bytes for $file"
    measure "$name" "${nginx_pid[$name]}" "${nginx_url[$name]}/$file"
  else
    measure "$name" "${server_pid[$name]}" "${server_url[$name]}/v1/planets/0/tiles/$TILE_PATH.$fmt?depth=$depth"
  fi
  echo "$2 $fmt $depth $name $rps $p99 $us $wrk_cpu" >>"$1"
}
# ROUNDS rounds over the tiles; each round starts one contender later in the list, so that none
# is always the first to run after another tile (or always the last): the VM's drift within a
# round falls on each alike. CONTENDERS_OF TILE prints the tile's contenders.
run_rounds() {  # RESULTS ROUNDS PREFIX CONTENDERS_OF
  local round t k contenders
  for round in $(seq "$2"); do
    for t in "${TILES[@]}"; do
      read -r fmt depth <<<"$t"
      file="$TILE_PATH-d$depth.$fmt"
      bytes=$(stat -c %s "$www/$file")
      read -r -a contenders <<<"$("$4" "$t")"
      for ((k = 0; k < ${#contenders[@]}; ++k)); do
        run_contender "$1" "$round" "${contenders[$(((k + round - 1) % ${#contenders[@]}))]}" |
          sed "s/^/$3/"
      done
    done
  done
}
# wrk_cpu%: wrk's CPU use in percent of one core; at 100 per wrk thread the client is the limit.
header() { printf "$1"'%-6s %5s %9s %-22s %10s %9s %9s %6s %8s %8s\n' tile depth bytes server 'req/s' 'p99_ms' 'p50_ms' errors 'cpu_us/req' 'wrk_cpu%'; }
declare -A chosen
nginx_variants_of() { local v; for v in "${cmp_variants[@]}"; do printf 'nginx:%s ' "$v"; done; }
if [ "$SELECT_ROUNDS" -gt 0 ]; then
  echo "selection: $SELECT_ROUNDS rounds of the nginx configurations alone"
  header "select "
  selection="$BENCH_TMP/select.txt"
  run_rounds "$selection" "$SELECT_ROUNDS" "select " nginx_variants_of
  while read -r fmt depth best; do
    chosen["$fmt $depth"]="$best"
    echo "chosen for $fmt depth $depth: $best (highest median req/s of the selection)"
  done < <(python3 - "$selection" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
for tile in dict.fromkeys((r[1], r[2]) for r in rows):
    med = lambda v: statistics.median(float(r[4]) for r in rows if (r[1], r[2], r[3]) == (*tile, v))
    print(*tile, max(dict.fromkeys(r[3] for r in rows if (r[1], r[2]) == tile), key=med))
PY
  )
fi
measured_contenders_of() {  # TILE: the servers, the tile's nginx (chosen, or every one), tmpfs
  local v
  printf '%s ' "${servers[@]}"
  if [ -n "${chosen[$1]:-}" ]; then printf '%s ' "${chosen[$1]}"; else nginx_variants_of; fi
  for v in "${tmpfs_variants[@]}"; do printf 'tmpfs-nginx:%s ' "$v"; done
}
results="$BENCH_TMP/cached.txt"
header ""
run_rounds "$results" "$REPEAT" "" measured_contenders_of
for name in "${servers[@]}"; do
  echo "generations ($name): $(curl -fs "${server_url[$name]}/metrics" | awk '$1 == "planet_generations_total" { print $2 }') (${#TILES[@]} expected: the tiles above, once each)"
done
# Per round and tile: each server against the round's nginx, the chosen configuration (without a
# selection: the fastest of that round, by req/s); then the medians of those paired ratios.
python3 - "$results" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
tiles = list(dict.fromkeys((r[1], r[2]) for r in rows))
servers = [s for s in dict.fromkeys(r[3] for r in rows) if not s.startswith("nginx:")]
print("medians over the rounds of the ratios within each round, against that round's nginx (the chosen configuration; without a selection, the fastest of the round)")
print(f"{'tile':<6} {'depth':>5} {'server':<17} {'req/s':>9} {'nginx best':>10} {'req/s ratio':>11} {'p99 ms':>7} {'nginx p99':>9} {'p99 ratio':>9} {'cpu us':>7} {'nginx us':>8} {'best variants'}")
for fmt, depth in tiles:
    rounds = sorted({r[0] for r in rows if (r[1], r[2]) == (fmt, depth)})
    best = {}
    for rd in rounds:
        ngx = [r for r in rows if (r[0], r[1], r[2]) == (rd, fmt, depth) and r[3].startswith("nginx:")]
        best[rd] = max(ngx, key=lambda r: float(r[4]))
    for s in servers:
        mine = {r[0]: r for r in rows if (r[1], r[2], r[3]) == (fmt, depth, s)}
        med = lambda f: statistics.median(f(rd) for rd in rounds)
        print(f"{fmt:<6} {depth:>5} {s:<17} {med(lambda rd: float(mine[rd][4])):>9.0f} "
              f"{med(lambda rd: float(best[rd][4])):>10.0f} "
              f"{med(lambda rd: float(mine[rd][4]) / float(best[rd][4])):>11.2f} "
              f"{med(lambda rd: float(mine[rd][5])):>7.2f} {med(lambda rd: float(best[rd][5])):>9.2f} "
              f"{med(lambda rd: float(best[rd][5]) / float(mine[rd][5])):>9.2f} "
              f"{med(lambda rd: float(mine[rd][6])):>7.1f} {med(lambda rd: float(best[rd][6])):>8.1f} "
              + ",".join(best[rd][3][6:] for rd in rounds))
# The same as ratios of the medians, against nginx's best configuration: the chosen one (without
# a selection, the variant of the highest median req/s over these rounds, which still favours
# nginx by the noise, though less than the round-by-round fastest).
print()
print("ratios of the medians over the rounds, against nginx's best configuration (the chosen one; without a selection, the variant of the highest median req/s)")
print(f"{'tile':<6} {'depth':>5} {'server':<17} {'req/s':>9} {'nginx best':>10} {'req/s ratio':>11} {'p99 ms':>7} {'nginx p99':>9} {'p99 ratio':>9} {'cpu us':>7} {'nginx us':>8} {'wrk cpu%':>8} {'nginx wrk%':>10} {'best variant'}")
for fmt, depth in tiles:
    med = lambda name, col: statistics.median(
        float(r[col]) for r in rows if (r[1], r[2], r[3]) == (fmt, depth, name))
    variants = [v for v in dict.fromkeys(r[3] for r in rows if (r[1], r[2]) == (fmt, depth))
                if v.startswith("nginx:")]
    best = max(variants, key=lambda v: med(v, 4))
    for s in servers:
        print(f"{fmt:<6} {depth:>5} {s:<17} {med(s, 4):>9.0f} {med(best, 4):>10.0f} "
              f"{med(s, 4) / med(best, 4):>11.2f} {med(s, 5):>7.2f} {med(best, 5):>9.2f} "
              f"{med(best, 5) / med(s, 5):>9.2f} {med(s, 6):>7.1f} {med(best, 6):>8.1f} "
              f"{med(s, 7):>8.0f} {med(best, 7):>10.0f} {best[6:]}")
PY
