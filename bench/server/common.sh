# Shared by the server benchmarks (bench/server/*.sh); sourced, not run. docs/benchmarks.md
# "Server" has the figures and how to read them.
#
# Environment:
#   BUILD_DIR   where bin/planet-server is (default: build, as scripts/build.sh makes it)
#   DURATION    seconds per wrk run (default 10)
#   SYSTEM_TCP_CC  the system's TCP congestion control for the run (root; put back at exit):
#               e.g. cubic, so that nginx too sends without BBR's pacing on loopback
#               (docs/benchmarks.md, "Pacing on loopback"). Default: left as it is.
#
# Everything listens on and talks to 127.0.0.1 only. Every process started here is stopped by
# its own PID when the script exits (trap), never by name.

set -euo pipefail

BENCH_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$BENCH_DIR/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
case "$BUILD_DIR" in /*) ;; *) BUILD_DIR="$ROOT/$BUILD_DIR" ;; esac
SERVER_BIN="$BUILD_DIR/bin/planet-server"
# The sources BUILD_DIR was configured from (for the facts printed).
SOURCE_DIR="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$BUILD_DIR/CMakeCache.txt" 2>/dev/null || true)"
SOURCE_DIR="${SOURCE_DIR:-$ROOT}"
DURATION="${DURATION:-10}"
NCPU="$(nproc)"

STARTED_PIDS=()
BENCH_TMP="$(mktemp -d /tmp/planet-bench.XXXXXX)"
chmod 755 "$BENCH_TMP"  # nginx's workers run as nobody when started as root

cleanup() {
  local pid
  for pid in "${STARTED_PIDS[@]:-}"; do
    [ -n "$pid" ] && kill "$pid" 2>/dev/null || true
  done
  for pid in "${STARTED_PIDS[@]:-}"; do
    [ -n "$pid" ] && wait "$pid" 2>/dev/null || true
  done
  rm -rf "$BENCH_TMP"
  if [ -n "${SAVED_TCP_CC:-}" ]; then
    sysctl -q -w net.ipv4.tcp_congestion_control="$SAVED_TCP_CC" || true
  fi
}
trap cleanup EXIT

SAVED_TCP_CC=""
if [ -n "${SYSTEM_TCP_CC:-}" ]; then
  current_tcp_cc="$(cat /proc/sys/net/ipv4/tcp_congestion_control)"
  if [ "$SYSTEM_TCP_CC" != "$current_tcp_cc" ]; then
    sysctl -q -w net.ipv4.tcp_congestion_control="$SYSTEM_TCP_CC" ||
      { echo "error: cannot set the TCP congestion control to $SYSTEM_TCP_CC (root?)" >&2; exit 1; }
    SAVED_TCP_CC="$current_tcp_cc"
  fi
fi

log() { echo "[$(date +%H:%M:%S)] $*" >&2; }
die() { echo "error: $*" >&2; exit 1; }

# wrk and nginx from Debian, installed only if missing (the one thing these scripts install).
ensure_tools() {
  local missing=() tool
  for tool in "$@"; do command -v "$tool" >/dev/null 2>&1 || missing+=("$tool"); done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  log "installing ${missing[*]} (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get install -y -q "${missing[@]}" >/dev/null 2>&1 ||
    { $sudo apt-get update -q >/dev/null && $sudo apt-get install -y -q "${missing[@]}" >/dev/null; }
  # Debian's nginx package may start a system nginx; these benchmarks run their own.
}

require_build() {
  [ -x "$SERVER_BIN" ] || die "$SERVER_BIN not found: run bash scripts/build.sh (or set BUILD_DIR)"
  command -v python3 >/dev/null || die "python3 is needed (scripts/install-deps.sh installs it)"
  command -v curl >/dev/null || die "curl is needed"
}

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()'
}

wait_http() {  # URL: wait up to 10 s for a 200
  local i
  for i in $(seq 100); do
    curl -fs -o /dev/null "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  die "$1 did not answer"
}

# start_server CPU_LIST FLAGS...: planet-server on a free port (SERVER_PORT, SERVER_PID, SERVER),
# pinned with taskset to CPU_LIST ("all" for no pinning), request logging off unless
# SERVER_LOG_LEVEL=info (the log is SERVER_LOG).
start_server() {
  local cpus="$1"; shift
  SERVER_PORT="$(free_port)"
  local pin=()
  [ "$cpus" != "all" ] && pin=(taskset -c "$cpus")
  SERVER_LOG="$BENCH_TMP/server-$SERVER_PORT.log"
  "${pin[@]}" "$SERVER_BIN" --address 127.0.0.1 --port "$SERVER_PORT" \
    --log-level "${SERVER_LOG_LEVEL:-warn}" "$@" >"$SERVER_LOG" 2>&1 &
  SERVER_PID=$!
  STARTED_PIDS+=("$SERVER_PID")
  SERVER="http://127.0.0.1:$SERVER_PORT"
  wait_http "$SERVER/healthz"
}

# start_planet_servers CPU_LIST THREADS TARGET: planet-server, and BEFORE_BIN (an earlier or
# throwaway build measured in the same rounds) if set, each pinned to CPU_LIST with THREADS I/O
# threads; sets url[NAME] (TARGET on it) and pid[NAME], which the caller declares as associative
# arrays, and names=(planet [before]); saves planet's reply to TARGET as www/tile.$fmt.
start_planet_servers() {
  local cpus="$1" threads="$2" target="$3"
  start_server "$cpus" --threads "$threads" --workers 1 --no-prewarm
  url[planet]="$SERVER$target"
  pid[planet]=$SERVER_PID
  names=(planet)
  if [ -n "${BEFORE_BIN:-}" ]; then
    [ -x "$BEFORE_BIN" ] || die "BEFORE_BIN $BEFORE_BIN is not an executable"
    SERVER_BIN="$BEFORE_BIN" start_server "$cpus" --threads "$threads" --workers 1 --no-prewarm
    url[before]="$SERVER$target"
    pid[before]=$SERVER_PID
    names+=(before)
  fi
  mkdir -p "$BENCH_TMP/www"
  curl -fs -o "$BENCH_TMP/www/tile.$fmt" "${url[planet]}"
  chmod -R a+rX "$BENCH_TMP/www"
}

stop_server() {
  kill "$SERVER_PID" 2>/dev/null || true
  wait "$SERVER_PID" 2>/dev/null || true
}

# nginx_directives VARIANT: the http-level directives of one nginx configuration under test.
# bench/server/nginx_best.sh measures them all; cached.sh runs several (NGINX_VARIANTS_CMP, default:
# the fastest ones found there, see docs/benchmarks.md) and compares against the fastest. Every variant has access logging off, as
# planet-server runs with request logging off.
NGINX_VARIANTS=(plain sendfile-nopush open-file-cache tuned no-sendfile directio)
nginx_directives() {
  case "$1" in
    plain)            # the issue's reference: sendfile on, otherwise nginx's defaults
      echo "sendfile on;" ;;
    sendfile-nopush)  # headers and file in full packets (TCP_CORK while sending)
      echo "sendfile on; tcp_nopush on;" ;;
    open-file-cache)  # no open()/fstat() per request, no reconnects every 1,000 requests
      echo "sendfile on; open_file_cache max=1000 inactive=60s; open_file_cache_valid 60s;"
      echo "keepalive_requests 100000000;" ;;
    tuned)            # bench/server's configuration up to 76e250e
      echo "sendfile on; tcp_nopush on; tcp_nodelay on; keepalive_timeout 65;"
      echo "keepalive_requests 100000000; open_file_cache max=1000 inactive=60s;"
      echo "open_file_cache_valid 60s;" ;;
    no-sendfile)      # read into nginx's buffers and write, as planet-server copies
      echo "sendfile off; output_buffers 2 512k; open_file_cache max=1000 inactive=60s;"
      echo "keepalive_requests 100000000;" ;;
    directio)         # page cache bypassed for files from 4 KiB (nginx's docs: for large files)
      echo "sendfile on; aio threads; directio 4k; open_file_cache max=1000 inactive=60s;"
      echo "keepalive_requests 100000000;" ;;
    *) die "unknown NGINX_VARIANT $1 (one of: ${NGINX_VARIANTS[*]})" ;;
  esac
}

# start_nginx CPU_LIST WORKERS ROOT: nginx in the foreground (daemon off) on a free port with a
# temporary configuration serving ROOT as static files (NGINX_PORT, NGINX_PID, NGINX), its http
# directives those of NGINX_VARIANT (nginx_directives), then NGINX_EXTRA's if set.
start_nginx() {
  local cpus="$1" workers="$2" root="$3"
  NGINX_PORT="$(free_port)"
  local dir="$BENCH_TMP/nginx-$NGINX_PORT"
  mkdir -p "$dir"
  local directives
  directives="$(nginx_directives "${NGINX_VARIANT:-plain}")${NGINX_EXTRA:+ $NGINX_EXTRA}"
  cat >"$dir/nginx.conf" <<CONF
worker_processes $workers;
pid $dir/nginx.pid;
error_log $dir/error.log warn;
events { worker_connections 4096; }
http {
  access_log off;
  $directives
  client_body_temp_path $dir/body;
  proxy_temp_path $dir/proxy;
  fastcgi_temp_path $dir/fastcgi;
  uwsgi_temp_path $dir/uwsgi;
  scgi_temp_path $dir/scgi;
  types {
    model/gltf-binary glb;
    application/vnd.google.draco drc;
    application/vnd.fractal-planet.fpt fpt;
  }
  server {
    listen 127.0.0.1:$NGINX_PORT;
    root $root;
  }
}
CONF
  local pin=()
  [ "$cpus" != "all" ] && pin=(taskset -c "$cpus")
  "${pin[@]}" nginx -p "$dir" -c "$dir/nginx.conf" -g 'daemon off;' >"$dir/stdout.log" 2>&1 &
  NGINX_PID=$!
  STARTED_PIDS+=("$NGINX_PID")
  NGINX="http://127.0.0.1:$NGINX_PORT"
  for _ in $(seq 100); do
    curl -s -o /dev/null "$NGINX/" 2>/dev/null && return 0
    sleep 0.1
  done
  cat "$dir/error.log" >&2
  die "nginx did not start"
}

stop_nginx() {
  kill "$NGINX_PID" 2>/dev/null || true  # SIGTERM: the master stops its workers
  wait "$NGINX_PID" 2>/dev/null || true
}

metric() {  # metric NAME: a planet-server metric's value (an integer)
  curl -fs "$SERVER/metrics" | awk -v n="$1" '$1 == n { printf "%d\n", $2 }'
}

# CPU time of a process and all its threads, in milliseconds: utime + stime of /proc/PID/stat
# (10 ms ticks), and the scheduler's nanosecond run time summed over /proc/PID/task/*/schedstat.
cpu_ms_stat() {
  awk -v hz="$(getconf CLK_TCK)" '{ printf "%.0f\n", ($14 + $15) * 1000 / hz }' "/proc/$1/stat"
}
cpu_ms_sched() {
  cat /proc/"$1"/task/*/schedstat | awk '{ s += $1 } END { printf "%.1f\n", s / 1e6 }'
}

# wrk_run URL [EXTRA...]: prints "requests_per_s p99_ms p50_ms errors" of one wrk run, and
# writes wrk's own CPU use (percent of one core, user + system) to $BENCH_TMP/wrk_cpu: near 100
# per wrk thread, the client is the limit, not the server.
# WRK_CPUS (default: all), WRK_THREADS, WRK_CONNECTIONS, DURATION.
wrk_run() {
  local url="$1"; shift
  local pin=()
  [ "${WRK_CPUS:-all}" != "all" ] && pin=(taskset -c "$WRK_CPUS")
  local out
  out="$(
    TIMEFORMAT='%U %S %R'
    { time "${pin[@]}" wrk -t"${WRK_THREADS:-1}" -c"${WRK_CONNECTIONS:-64}" -d"${DURATION}s" \
      --latency "$@" "$url" 2>>"$BENCH_TMP/wrk.log"; } 2>"$BENCH_TMP/wrk.times"
  )"
  awk 'END { printf "%.0f\n", ($1 + $2) * 100 / $3 }' "$BENCH_TMP/wrk.times" >"$BENCH_TMP/wrk_cpu"
  echo "$out" >>"$BENCH_TMP/wrk.log"
  echo "$out" | awk '
    function ms(v) {
      if (v ~ /us$/) return v / 1000; if (v ~ /ms$/) return v + 0; if (v ~ /s$/) return v * 1000
      return v }
    /Requests\/sec:/ { rps = $2 }
    $1 == "50%" { p50 = ms($2) }
    $1 == "99%" { p99 = ms($2) }
    /Non-2xx or 3xx/ { err += $NF }
    /Socket errors:/ { gsub(/[a-z:,]/, " "); err += $1 + $2 + $3 + $4 }
    END { printf "%.0f %.3f %.3f %d\n", rps, p99, p50, err }'
}

machine_facts() {
  echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'),"\
    "$(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo), $(. /etc/os-release; echo "$PRETTY_NAME"),"\
    "kernel $(uname -r)"
  echo "tools: $(wrk --version 2>&1 | head -1 | cut -d' ' -f1-2), $(nginx -v 2>&1 | cut -d' ' -f3),"\
    "curl $(curl --version | head -1 | cut -d' ' -f2); load average now: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "tcp: congestion control $(cat /proc/sys/net/ipv4/tcp_congestion_control)"\
    "${SAVED_TCP_CC:+(set for this run; was $SAVED_TCP_CC) }for nginx and wrk; planet-server"\
    "from 3e9b999 on, on 127.0.0.1 with --congestion-control auto, uses cubic (congestion_control.h)"
  local rev
  if git -C "$SOURCE_DIR" rev-parse --short HEAD >/dev/null 2>&1; then
    rev="$(git -C "$SOURCE_DIR" rev-parse --short HEAD)"
    git -C "$SOURCE_DIR" diff --quiet HEAD -- generator proto server CMakeLists.txt 2>/dev/null ||
      rev="$rev, with uncommitted changes to the code"
  else
    rev="$(cat "$SOURCE_DIR/.commit" 2>/dev/null | cut -c1-7 || true)"  # a git archive
    rev="${rev:-unknown revision}"
  fi
  echo "server: $SERVER_BIN (sources $SOURCE_DIR, $rev)"
}

# cached_bench_setup: what cached.sh and nginx_best.sh share — the tools, MODE (pinned: the server
# under test on CPU 0 and wrk on CPU 1; shared: everything on both), REPEAT, the tiles
# (TILE_PATH at depths 6 and 8, fpt and glb) and each mode's CPUs and thread counts.
cached_bench_setup() {
  ensure_tools wrk nginx
  require_build
  MODE="${MODE:-pinned}"
  REPEAT="${REPEAT:-1}"
  TILE_PATH="${TILE_PATH:-CTRLCTRLCT}"
  TILES=("fpt 6" "fpt 8" "glb 6" "glb 8")
  # BENCH_TILES="glb 8,fpt 8": only these (format and depth, comma-separated).
  if [ -n "${BENCH_TILES:-}" ]; then IFS=, read -r -a TILES <<<"$BENCH_TILES"; fi
  if [ "$MODE" = pinned ]; then
    SRV_CPUS=0; WRK_CPUS=1; WRK_THREADS=1; IO_THREADS=1; NGINX_WORKERS=1
  else
    SRV_CPUS=all; WRK_CPUS=all; WRK_THREADS=2; IO_THREADS=2; NGINX_WORKERS=2
  fi
  export WRK_CPUS WRK_THREADS WRK_CONNECTIONS=64
}
