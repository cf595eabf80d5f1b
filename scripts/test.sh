#!/usr/bin/env bash
# Installs what the tests need, builds, and runs every test (GoogleTest suites, the spec's Python
# reference implementation) through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
