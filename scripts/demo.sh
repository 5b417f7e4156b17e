#!/usr/bin/env bash
# The main job: the paper's circle experiment in simulation (ODE arm, rendered PSVS images, detector,
# rigid fit, ViSP servo), ending with the error table next to the paper's Table 2 and the files.
set -euo pipefail
cd "$(dirname "$0")/.."
./build/bin/humanpt run --config configs/sim_circle.yaml --out results/circle
