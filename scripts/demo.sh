#!/usr/bin/env bash
# The main job: renders unseen complex images of the TOB and runs `humanpt detect` on them.
set -euo pipefail
cd "$(dirname "$0")/.."
out=results/samples
rm -rf "$out"
./build/bin/psvs_render --config configs/psvs_example.yaml --out "$out" --count 2 --seed "${SEED:-$RANDOM}"
./build/bin/humanpt detect --config configs/psvs_example.yaml "$out"/*.png
echo "JSON lines: ./build/bin/humanpt detect --config configs/psvs_example.yaml --json $out/*.png"
echo "ground truth: $out/truth.jsonl"
