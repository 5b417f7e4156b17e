#!/bin/sh
# Fuzzes the inputs for a bounded time with libFuzzer (ASan + UBSan), one target after the other:
#   fuzz_config    the strict YAML config loader through every section reader
#   fuzz_csv       the CSV readers: states.csv, path.csv, the operator's path, the hand-eye's poses
#   fuzz_files     the calibration files: camera.yaml / camera.xml and its covariance, a vpPoseVector
#                  pose, calibrate-cell's reference.yaml, OpenCV's stereo intrinsics.yml / extrinsics.yml
#   fuzz_image     the `files` image source on arbitrary bytes (header checks, decoder errors)
#   fuzz_detector  the detector on arbitrary pixels (full frame and tracking)
# Usage: scripts/fuzz_inputs.sh [seconds per target (default 60)] [target ...]
# Builds with clang in build-fuzz-inputs/, every library instrumented for coverage. Each run prints its
# final stats (stat::number_of_executed_units); a finding leaves crash-* in build-fuzz-inputs/ and exits 1.
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=${*:-"fuzz_config fuzz_csv fuzz_files fuzz_image fuzz_detector"}
command -v clang++ >/dev/null || { echo "fuzz_inputs: clang++ not found (apt-get install -y clang)" >&2; exit 2; }
launcher=""
command -v ccache >/dev/null 2>&1 && launcher=-DCMAKE_CXX_COMPILER_LAUNCHER=ccache
# shellcheck disable=SC2086  # $launcher is empty or one option
CC=clang CXX=clang++ cmake -S . -B build-fuzz-inputs -G Ninja $launcher -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHUMANPT_BUILD_FUZZ=ON \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DHUMANPT_BUILD_TESTS=OFF -DHUMANPT_BUILD_BENCH=OFF >/dev/null
# shellcheck disable=SC2086
ninja -C build-fuzz-inputs -j2 $targets
mkdir -p build-fuzz-inputs/corpus
for t in $targets; do
  corpus=build-fuzz-inputs/corpus/$t
  mkdir -p "$corpus"
  case $t in  # seeds: real inputs of each kind
    fuzz_config) cp configs/*.yaml "$corpus/" ;;
    fuzz_csv) printf 's_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,3,4,5,6\n1,2,3,4,5,6,7\n' > "$corpus/path.csv"
              printf 't_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,3,4,5,6\n1,2,3,4,5,6,7\n' > "$corpus/operator.csv"
              printf 'image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\na.png,1,2,3,4,5,6\n' > "$corpus/poses.csv" ;;
    fuzz_files) cp tests/data/visp_franka_eye_in_hand/*.xml tests/data/visp_franka_eye_in_hand/franka_pose_rPe_1.yaml "$corpus/"
                printf '%%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ -0.1, 0.01, 0., 0., 0. ]\n' > "$corpus/camera.yaml" ;;
    fuzz_image) [ -d /usr/share/visp-images-data ] && find /usr/share/visp-images-data -name '*.p?m' | head -5 |
                  while read -r f; do cp "$f" "$corpus/"; done || true ;;
    fuzz_detector) ;;
  esac
  echo "fuzz_inputs: $t for $seconds s"
  (cd build-fuzz-inputs && "./bin/$t" -max_total_time="$seconds" -rss_limit_mb=2048 -print_final_stats=1 "corpus/$t")
done
