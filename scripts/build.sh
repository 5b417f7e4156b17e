#!/usr/bin/env bash
# Configures and builds HumanPT into build/ (Release, Ninja, 2 jobs: the machines here have 2 cores).
# Uses ccache when it is installed (rebuilds of other checkouts of the same tree then take minutes).
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
cmake --build build -j "${JOBS:-2}"
