#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz, each for a fixed time, from the committed seed corpora
# (tests/fuzz/corpus/<target>/, and tests/data's tiles for the decoders). Builds them first, with
# ASan + UBSan, in build-asan/ (scripts/sanitize.sh address shares it).
#   bash scripts/fuzz.sh                  # 300 s per target
#   bash scripts/fuzz.sh 10               # CI: 10 s per target
#   bash scripts/fuzz.sh 3600 path_fuzz   # one target for an hour
# New inputs go to build-asan/fuzz-corpus/<target>/ (kept between runs); a crash is written to
# build-asan/fuzz-crashes/ and fails the run. Each target's executions per second are printed at
# the end (docs/benchmarks.md lists what they reach).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-300}"
shift || true
all=(target_fuzz stream_message_fuzz tile_decoder_fuzz path_fuzz http_session_fuzz)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=("${all[@]}"); fi

bash scripts/install-deps.sh
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DPLANET_BUILD_BENCHMARKS=OFF -DPLANET_SANITIZE=address,undefined -DPLANET_BUILD_FUZZERS=ON \
  >/dev/null
cmake --build build-asan --target "${targets[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
mkdir -p build-asan/fuzz-crashes
summary=()
for target in "${targets[@]}"; do
  corpus=build-asan/fuzz-corpus/$target
  mkdir -p "$corpus"
  seeds=()
  # Not every target has committed seeds of its own: the decoders' are tests/data's tiles.
  if [ -d "tests/fuzz/corpus/$target" ]; then seeds+=("tests/fuzz/corpus/$target"); fi
  if [ "$target" = tile_decoder_fuzz ]; then seeds+=(tests/data/glb tests/data/drc tests/data/fpt); fi
  log=build-asan/fuzz-$target.log
  echo "fuzz: $target for ${seconds} s"
  if ! "build-asan/bin/$target" -max_total_time="$seconds" -print_final_stats=1 -timeout=60 \
       -rss_limit_mb=2048 -max_len=8192 -artifact_prefix=build-asan/fuzz-crashes/"$target"- \
       "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz: $target FAILED (input in build-asan/fuzz-crashes/)" >&2
    exit 1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  summary+=("$(printf '%-20s %10s runs %8s exec/s' "$target" "${runs:-?}" "${rate:-?}")")
done
printf 'fuzz: %s\n' "${summary[@]}"
