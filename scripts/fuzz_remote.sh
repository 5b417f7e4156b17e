#!/bin/sh
# Fuzzes the robot server for a bounded time with libFuzzer (ASan + UBSan), one target after the other:
#   fuzz_remote_decode  the request and reply decoders on arbitrary bytes
#   fuzz_remote_server  RobotServer::answer(): sequences of arbitrary (multipart) messages, end to end
# Usage: scripts/fuzz_remote.sh [seconds per target (default 60)] [target ...]
# Builds with clang in build-fuzz-remote/ (its own folder: fuzz/alter has its own). Each run prints its
# final stats (stat::number_of_executed_units); a finding leaves crash-* in build-fuzz-remote/ and exits 1.
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=${*:-"fuzz_remote_decode fuzz_remote_server"}
command -v clang++ >/dev/null || { echo "fuzz_remote: clang++ not found (apt-get install -y clang)" >&2; exit 2; }
CC=clang CXX=clang++ cmake -S . -B build-fuzz-remote -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHUMANPT_BUILD_FUZZ=ON \
  -DHUMANPT_BUILD_TESTS=OFF -DHUMANPT_BUILD_BENCH=OFF >/dev/null
# shellcheck disable=SC2086
ninja -C build-fuzz-remote -j2 $targets

# Seeds of the decoder: a valid request of each kind (magic HPTR, version 1, type, kind 0, seq, length, payload).
corpus=build-fuzz-remote/fuzz_remote_corpus
mkdir -p "$corpus"
printf 'HPTR\001\000\002\000\001\000\000\000\000\000\000\000' > "$corpus/read"
printf 'HPTR\001\000\001\000\002\000\000\000\000\000\000\000' > "$corpus/start"
{ printf 'HPTR\001\000\003\000\003\000\000\000\060\000\000\000'; head -c 48 /dev/zero; } > "$corpus/command"
{ printf 'HPTR\001\000\005\000\004\000\000\000\140\000\000\000'; head -c 96 /dev/zero; } > "$corpus/place_flange"
{ printf 'HPTR\001\000\004\001\005\000\000\000\003\000\000\000'; printf '\002\000\000'; } > "$corpus/stop_reply"
# Replies (the client's decoder): read with one joint, start with period_s = 1.0.
{ printf 'HPTR\001\000\002\001\006\000\000\000\170\000\000\000\000\000\000'; head -c 108 /dev/zero; printf '\001'; head -c 8 /dev/zero; } > "$corpus/read_reply"
{ printf 'HPTR\001\000\001\001\007\000\000\000\014\000\000\000\000\000\000'; printf '\000\000\000\000\000\000\360\077\001'; } > "$corpus/start_reply"

# Seeds of the server: messages framed as count byte, then per frame a u16 length and the bytes.
server_corpus=build-fuzz-remote/fuzz_remote_server_corpus
mkdir -p "$server_corpus"
frame() {  # frame FILE LENGTH: one frame of the decoder seed FILE
  printf "\\$(printf '%03o' $(($2 % 256)))\\$(printf '%03o' $(($2 / 256)))"
  cat "$1"
}
for kind in read start command place_flange; do
  len=$(wc -c < "$corpus/$kind")
  { printf '\001'; frame "$corpus/$kind" "$len"; } > "$server_corpus/$kind"
done
# A session: start, command, read, stop, each one frame; then the two-frame command that used to kill the server.
{ for kind in start command read; do printf '\001'; frame "$corpus/$kind" "$(wc -c < "$corpus/$kind")"; done
  printf '\002'; frame "$corpus/command" 64; frame "$corpus/command" 64; } > "$server_corpus/session_multipart"
printf '\001\000\000' > "$server_corpus/empty_frame"
printf '\000' > "$server_corpus/no_frame"

status=0
for t in $targets; do
  case $t in
    fuzz_remote_decode) c=$corpus; max_len=2100 ;;
    fuzz_remote_server) c=$server_corpus; max_len=8192 ;;
    *) echo "fuzz_remote: unknown target $t" >&2; exit 2 ;;
  esac
  echo "== $t: $seconds s"
  ./build-fuzz-remote/bin/"$t" -max_total_time="$seconds" -max_len="$max_len" -print_final_stats=1 \
    -artifact_prefix=build-fuzz-remote/ "$c" || status=1
done
exit $status
