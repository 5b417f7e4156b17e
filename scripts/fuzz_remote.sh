#!/bin/sh
# Fuzzes the robot server's message decoder (fuzz/remote) for a bounded time with libFuzzer.
# Usage: scripts/fuzz_remote.sh [seconds (default 60)]. Builds with clang in build-fuzz-remote/ (its own folder: fuzz/alter has its own).
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-60}
command -v clang++ >/dev/null || { echo "fuzz_remote: clang++ not found (apt-get install -y clang)" >&2; exit 2; }
CC=clang CXX=clang++ cmake -S . -B build-fuzz-remote -G Ninja -DHUMANPT_BUILD_FUZZ=ON -DHUMANPT_BUILD_TESTS=OFF \
  -DHUMANPT_BUILD_BENCH=OFF >/dev/null
ninja -C build-fuzz-remote -j2 fuzz_remote_decode
corpus=build-fuzz-remote/fuzz_remote_corpus
mkdir -p "$corpus"
# Seeds: a valid request of each kind (magic HPTR, version 1, type, kind 0, seq, length, payload).
printf 'HPTR\001\000\002\000\001\000\000\000\000\000\000\000' > "$corpus/read"
printf 'HPTR\001\000\001\000\002\000\000\000\000\000\000\000' > "$corpus/start"
{ printf 'HPTR\001\000\003\000\003\000\000\000\060\000\000\000'; head -c 48 /dev/zero; } > "$corpus/command"
{ printf 'HPTR\001\000\005\000\004\000\000\000\140\000\000\000'; head -c 96 /dev/zero; } > "$corpus/place_flange"
{ printf 'HPTR\001\000\004\001\005\000\000\000\003\000\000\000'; printf '\002\000\000'; } > "$corpus/stop_reply"
# Replies (the client's decoder): read with one joint, start with period_s = 1.0.
{ printf 'HPTR\001\000\002\001\006\000\000\000\170\000\000\000\000\000\000'; head -c 108 /dev/zero; printf '\001'; head -c 8 /dev/zero; } > "$corpus/read_reply"
{ printf 'HPTR\001\000\001\001\007\000\000\000\014\000\000\000\000\000\000'; printf '\000\000\000\000\000\000\360\077\001'; } > "$corpus/start_reply"
./build-fuzz-remote/bin/fuzz_remote_decode -max_total_time="$seconds" -max_len=2100 -print_final_stats=1 "$corpus"
