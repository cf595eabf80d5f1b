#!/usr/bin/env bash
# Builds with clang and a sanitizer, each in its own build directory, and runs the C++ tests there:
#   bash scripts/sanitize.sh address   # ASan + UBSan, every C++ test suite   (build-asan/)
#   bash scripts/sanitize.sh thread    # TSan, the server and client suites     (build-tsan/)
# Any report fails the run (-fno-sanitize-recover, halt_on_error). Extra arguments go to ctest,
# e.g. `bash scripts/sanitize.sh thread -R Stream`. The address build also holds the fuzz targets
# (tests/fuzz, scripts/fuzz.sh), which share its instrumented libraries.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
kind="${1:?usage: sanitize.sh address|thread [ctest arguments]}"
shift
case "$kind" in
  address)
    dir=build-asan
    flags=(-DPLANET_SANITIZE=address,undefined -DPLANET_BUILD_FUZZERS=ON)
    targets=(generator_tests proto_tests server_tests client_tests planet_cli_tests)
    labels='generator|proto|server|client|cli'
    ;;
  thread)
    dir=build-tsan
    flags=(-DPLANET_SANITIZE=thread)
    targets=(server_tests client_tests)
    labels='server|client'
    ;;
  *)
    echo "sanitize.sh: unknown sanitizer '$kind' (address or thread)" >&2
    exit 2
    ;;
esac
# RelWithDebInfo: optimised enough that the suites' timeouts hold, with line numbers in reports.
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DPLANET_BUILD_BENCHMARKS=OFF "${flags[@]}" >/dev/null
cmake --build "$dir" --target "${targets[@]}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
ctest --test-dir "$dir" --output-on-failure -j "$(nproc)" -L "^($labels)\$" "$@"
