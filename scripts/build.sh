#!/usr/bin/env bash
# Configures and builds HumanPT into build/ (Release, Ninja, 2 jobs: the machines here have 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "${JOBS:-2}"
