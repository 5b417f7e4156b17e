#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/, -O1 -g1, leak
# detection ON, ctest -j TEST_JOBS), then ThreadSanitizer on the tests that use threads (build-tsan/, the
# robot server and client: build targets matching TSAN_TARGETS_REGEX, ctest names matching
# TSAN_TESTS_REGEX, both "[Rr]emote" by default: test_remote_* and the Remote* suites). Benchmarks are
# not built. Uses ccache when installed. Each stage prints its wall time and CPU seconds.
#
#   ./scripts/test_sanitizers.sh          # both
#   ./scripts/test_sanitizers.sh asan     # only ASan+UBSan
#   ./scripts/test_sanitizers.sh tsan     # only TSan
#   SAN_TARGETS="test_core test_path" ./scripts/test_sanitizers.sh asan
#                                         # a part: build these targets, run these binaries (2 at a time)
#   SAN_TARGETS="test_core test_path" SAN_TESTS="^(Config|Path)" ./scripts/test_sanitizers.sh asan
#                                         # build these targets, run the ctest names matching
#
# Cost (measured cold, ccache misses, in CPU seconds; a 2-core machine's wall time is about half):
# an ASan object takes 1.9-2.6 times its Release build (servo.cpp: 8.4 Release, 19.2 at -O1 -g, 13.8
# at -O1 -g1); the whole ASan build is 226 objects, about 2 700 CPU s at -g1 (estimated from 87
# objects measured); TSan for test_remote_server, 24 objects, 163 CPU s. Details: docs/bad_input.md.
#
# Leaks that belong to a library, not to HumanPT, are suppressed in scripts/sanitizer/lsan.supp, and races
# inside uninstrumented libraries (libzmq, libsodium) in scripts/sanitizer/tsan.supp (each entry says
# why). Every other leak, any ASan error, any UBSan report and any other race fails the run.
# Plugins: leaks are attributable only while the plugin is still mapped at exit (the loader keeps them
# loaded, RTLD_NODELETE); a leak from an unloaded plugin shows as <unknown module>.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=${JOBS:-2}
test_jobs=${TEST_JOBS:-$jobs}  # ctest -j (TEST_JOBS=1: one test at a time, beside another job)
what=${1:-all}
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -g1 (line tables) is enough for file:line and inlined frames in every report and compiles 15-28 %
# faster than -g (four objects measured). With any -g, ccache hashes the working folder, so another
# checkout's sanitizer objects never hit; the paths in the debug information are relative to ccache's
# base_dir anyway.
export CCACHE_NOHASHDIR=1

configure() {  # <dir> <sanitizer flags>
  local dir=$1 flags=$2
  # -fsanitize makes gcc link with --no-as-needed from libasan on (its spec), where Debian's default is
  # --as-needed: every library named on a link line would then be loaded, ViSP's and OpenCV's highgui
  # among them, which bring Qt 5 into the Qt 6 window (test gui.ldd_no_qt5). Restored for our links.
  local link_flags="$flags -Wl,--as-needed"
  cmake -S . -B "$dir" -G Ninja "${launcher[@]}" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -fno-omit-frame-pointer $flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$link_flags" -DCMAKE_SHARED_LINKER_FLAGS="$link_flags" \
    -DCMAKE_MODULE_LINKER_FLAGS="$link_flags" \
    -DHUMANPT_BUILD_BENCH=OFF -DCMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE=PRE_TEST \
    -DHUMANPT_TEST_TIMEOUT_SCALE=10 >/dev/null
}
# PRE_TEST: gtest_discover_tests lists a binary's tests when ctest runs, not after its link. At link
# time its 5 s limit failed the build here (test_servo's ASan binary took longer to list its tests on a
# loaded machine, and ninja stopped); with SAN_TARGETS the binaries run themselves and are never listed.

seconds() { date +%s; }
# CPU seconds (user + sys) of every finished child so far: less sensitive to a shared machine's load than
# the wall time; a stage's cost is the difference, and its 2-core wall time about half of it.
cpu_seconds() {  # <variable>: `times` in this shell (a subshell would count only its own children)
  local f; f=$(mktemp); times > "$f"
  printf -v "$1" '%s' "$(sed -n 2p "$f" | awk '{ split($1, u, "m"); split($2, s, "m");
    printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }')"; rm -f "$f"; }

if [ "$what" = all ] || [ "$what" = asan ]; then
  t0=$(seconds); cpu_seconds c0
  configure build-asan "-fsanitize=address,undefined -fno-sanitize-recover=undefined"
  # shellcheck disable=SC2086  # SAN_TARGETS is a list of target names
  cmake --build build-asan -j "$jobs" ${SAN_TARGETS:+--target $SAN_TARGETS}
  t1=$(seconds); cpu_seconds c1
  # detect_leaks=1 is ASan's default on Linux, stated here so that nobody turns it off by accident.
  # fast_unwind_on_malloc=0: leak stacks go on through libraries built without frame pointers, so that
  # a leak can be attributed (and a library's leak suppressed by its real caller).
  export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:fast_unwind_on_malloc=0:strict_init_order=1"
  export LSAN_OPTIONS="suppressions=$root/scripts/sanitizer/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  if [ -n "${SAN_TARGETS:-}" ] && [ -z "${SAN_TESTS:-}" ]; then
    # Only these targets were built: run each test binary itself (ctest would list the others as missing),
    # TEST_JOBS of them at a time (one process per binary, not per test as under ctest: each ASan process
    # start and exit leak scan costs CPU). A binary's output is shown when it fails, and kept in
    # build-asan/sanitizer-logs/.
    mkdir -p build-asan/sanitizer-logs
    run_binary() {
      local t=$1 s0 log=build-asan/sanitizer-logs/$1.log
      s0=$(date +%s)
      if "build-asan/bin/$t" --gtest_brief=1 > "$log" 2>&1; then
        echo "sanitizers: $t passed in $(($(date +%s) - s0)) s"
      else
        echo "sanitizers: $t FAILED after $(($(date +%s) - s0)) s:"; cat "$log"; return 1
      fi
    }
    export -f run_binary
    # shellcheck disable=SC2086  # SAN_TARGETS is a list of target names
    printf '%s\n' $SAN_TARGETS | xargs -P "$test_jobs" -I{} bash -c 'run_binary "$1"' _ {}
  else
    ctest --test-dir build-asan --output-on-failure -j "$test_jobs" --timeout 1200 ${SAN_TESTS:+-R "$SAN_TESTS"}
  fi
  t2=$(seconds); cpu_seconds c2
  echo "sanitizers: ASan+UBSan build $((t1 - t0)) s ($((c1 - c0)) CPU s), tests $((t2 - t1)) s ($((c2 - c1)) CPU s)"
fi

if [ "$what" = all ] || [ "$what" = tsan ]; then
  t0=$(seconds); cpu_seconds c0
  configure build-tsan "-fsanitize=thread"
  # Only what the threaded tests need: the matching targets (they depend on humanpt and the plugins).
  target_re=${TSAN_TARGETS_REGEX:-[Rr]emote}
  mapfile -t targets < <(cmake --build build-tsan --target help | sed -n 's/^\([^ :/]*\):.*/\1/p' |
                         grep -E "$target_re" | grep -v -E '\.(o|i|s|so|a)$' | sort -u)
  if [ ${#targets[@]} -eq 0 ]; then
    echo "sanitizers: no build target matches '$target_re'" >&2
    exit 1
  fi
  cmake --build build-tsan -j "$jobs" --target "${targets[@]}"
  t1=$(seconds); cpu_seconds c1
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$root/scripts/sanitizer/tsan.supp"
  ctest --test-dir build-tsan --output-on-failure -j "$test_jobs" --timeout 1200 -R "${TSAN_TESTS_REGEX:-[Rr]emote}"
  t2=$(seconds); cpu_seconds c2
  echo "sanitizers: TSan build $((t1 - t0)) s ($((c1 - c0)) CPU s), tests $((t2 - t1)) s ($((c2 - c1)) CPU s)"
fi
