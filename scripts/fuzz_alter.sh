#!/usr/bin/env bash
# Builds the ALTER frame-decoder fuzzer with clang in build-fuzz and runs it for a bounded time.
# Usage: scripts/fuzz_alter.sh [seconds, default 60] [extra libFuzzer flags...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
shift || true
command -v clang++ >/dev/null || { echo "fuzz_alter.sh: clang++ not found (apt-get install -y clang)" >&2; exit 2; }
cmake -S "$root" -B "$root/build-fuzz" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHUMANPT_BUILD_FUZZ=ON -DHUMANPT_BUILD_TESTS=OFF -DHUMANPT_BUILD_BENCH=OFF >/dev/null
ninja -C "$root/build-fuzz" -j2 fuzz_alter_decode
corpus="$root/build-fuzz/fuzz_alter_corpus"
mkdir -p "$corpus" "$root/build-fuzz/fuzz_alter_artifacts"
# Seeds: one valid frame of each type (zero payload), so the fuzzer starts past the checksum.
zeros() { for ((i = 0; i < $1; ++i)); do printf '\\x00'; done; }
printf "\xa5\x52\x00\x1a$(zeros 26)\x14\x6c" > "$corpus/seed_report"
printf "\xa5\x43\x00\x19$(zeros 25)\xe7\x5c" > "$corpus/seed_correction"
printf "\xa5\x50\x00\x18$(zeros 24)\xd2\x68" > "$corpus/seed_place"
printf '\xa5\x53\x00\x00\xf9\x53' > "$corpus/seed_start"
printf '\xa5\x41\x00\x01\x00\x07\x42' > "$corpus/seed_place_ack"
"$root/build-fuzz/bin/fuzz_alter_decode" "$corpus" -max_total_time="$seconds" -print_final_stats=1 \
  -artifact_prefix="$root/build-fuzz/fuzz_alter_artifacts/" "$@"
