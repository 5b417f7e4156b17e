#!/usr/bin/env bash
# Runs every test (GTest unit and integration suites) through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/build.ninja ] || ./scripts/build.sh
cmake --build build -j "${JOBS:-2}"
ctest --test-dir build --output-on-failure -j "${JOBS:-2}" --timeout 600
