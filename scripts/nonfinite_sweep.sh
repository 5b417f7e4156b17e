#!/usr/bin/env bash
# Issue 11's target "0 non-finite numbers in any written file over the fuzz corpora and the bad-input
# table", as a script: feeds hostile inputs to the commands that write files a robot or a person reads
# (`humanpt path`: path.csv, segments JSON, VAL II, URScript; `humanpt run` and `calibrate-tip` configs),
# then scans every text file they wrote for a non-finite number (nan, inf, infinity, any sign or case).
#
#   ./scripts/nonfinite_sweep.sh            # the bad-input table, plus the fuzz corpus when it is there
#   CORPUS=DIR ./scripts/nonfinite_sweep.sh # another corpus of CSV files (default build-fuzz-inputs/corpus/fuzz_csv)
#
# Inputs:
# - the table: a states.csv recorded here (the simulated trapezium), each of 13 hostile tokens (nan, -nan,
#   NaN, inf, -inf, Infinity, 1e308, -1e308, 1e400, 1e-400, an empty field, 0x1p3, 1.5.2) put into each of
#   7 columns (t_s, x_mm, y_mm, yaw_deg, roll_deg, xp_mm, true_x_mm) at the first, a middle and the last
#   row: 273 files through `humanpt path`; hostile values for path's options; 8 configs with a hostile
#   number in a section that `run` and `calibrate-tip` read.
# - the corpus: every file libFuzzer kept for fuzz_csv (scripts/fuzz_inputs.sh), as a states.csv.
# Prints a summary per group (inputs, exit codes, files written, non-finite numbers) and exits 1 when any
# written file holds a non-finite number (each one listed), 0 otherwise. Needs build/ (./scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
bin=$root/build/bin/humanpt
[ -x "$bin" ] || { echo "nonfinite_sweep: $bin not found: run ./scripts/build.sh first" >&2; exit 2; }
corpus=${CORPUS:-$root/build-fuzz-inputs/corpus/fuzz_csv}
work=$(mktemp -d "${TMPDIR:-/tmp}/humanpt_nonfinite.XXXXXX")
trap 'rm -rf "$work"' EXIT

found_total=0 files_total=0 inputs_total=0
findings=$work/findings.txt
: > "$findings"

# Every text file under a folder: how many non-finite numbers it holds (PNG plots are pixels, not numbers).
scan() {  # <folder> -> adds to files_total, found_total; lists each finding
  local dir=$1 f n
  [ -d "$dir" ] || return 0
  while IFS= read -r -d '' f; do
    case $f in *.png) continue ;; esac
    files_total=$((files_total + 1))
    n=$(grep -c -i -E '(^|[^a-z_])[-+]?(nan|inf|infinity)([^a-z_]|$)' "$f" || true)
    if [ "$n" -gt 0 ]; then
      found_total=$((found_total + n))
      grep -n -i -E '(^|[^a-z_])[-+]?(nan|inf|infinity)([^a-z_]|$)' "$f" | sed -n "1,3s|^|$f:|p" >> "$findings"
    fi
  done < <(find "$dir" -type f -print0)
}

declare -A codes
group_start() { group=$1; group_inputs=0; group_files0=$files_total; group_found0=$found_total; codes=(); }
group_end() {
  local summary="" c
  printf '\r%40s\r' '' >&2  # clear the progress line
  for c in $(printf '%s\n' "${!codes[@]}" | sort -n); do summary+=" exit $c: ${codes[$c]},"; done
  printf '%-44s %5d inputs |%s files written %d, non-finite numbers %d\n' "$group" "$group_inputs" "${summary%,}" \
    $((files_total - group_files0)) $((found_total - group_found0))
}
# One command on one input, its outputs in a fresh folder that is then scanned.
run_case() {  # <label> <command...>  (the command writes under $out)
  local code=0
  group_inputs=$((group_inputs + 1)); inputs_total=$((inputs_total + 1))
  timeout 60 "${@:2}" > "$work/last.log" 2>&1 || code=$?
  codes[$code]=$(( ${codes[$code]:-0} + 1 ))
  if [ "$code" -ge 124 ]; then echo "nonfinite_sweep: $1: exit $code (timeout or signal)" >&2; cat "$work/last.log" >&2; fi
  scan "$out"
  rm -rf "$out"
  if [ $((inputs_total % 25)) -eq 0 ]; then printf '\r%d inputs ...' "$inputs_total" >&2; fi
}
path_case() {  # <label> <states.csv> [path options...]
  out=$work/out
  mkdir -p "$out"
  run_case "$1" "$bin" path "$2" --out "$out" --val2 "$out/P.PG" --urscript "$out/p.script" "${@:3}"
}

echo "nonfinite_sweep: recording a states.csv (the simulated trapezium) ..." >&2
"$bin" run --config configs/sim_trapezium.yaml --out "$work/rec" --quiet > "$work/rec.log" 2>&1 ||
  { cat "$work/rec.log" >&2; echo "nonfinite_sweep: the recording failed" >&2; exit 2; }
states=$work/rec/states.csv
rows=$(($(grep -c -v '^#' "$states") - 1))  # data rows after the header
header_line=$(awk '!/^#/ { print NR; exit }' "$states")

group_start "recorded path (the baseline, must write)"
path_case baseline "$states"
group_end
[ "${codes[0]:-0}" -eq 1 ] || { echo "nonfinite_sweep: humanpt path failed on the recorded file" >&2; exit 2; }

group_start "states.csv with a hostile number"
tokens=(nan -nan NaN inf -inf Infinity 1e308 -1e308 1e400 1e-400 "" 0x1p3 1.5.2)
for column in t_s x_mm y_mm yaw_deg roll_deg xp_mm true_x_mm; do
  col=$(awk -F, -v L="$header_line" -v N="$column" 'NR == L { for (i = 1; i <= NF; ++i) if ($i == N) print i; exit }' "$states")
  for row in 1 $((rows / 2)) "$rows"; do
    line=$((header_line + row))
    for tok in "${tokens[@]}"; do
      f=$work/bad.csv
      awk -F, -v OFS=, -v L="$line" -v C="$col" -v T="$tok" 'NR == L { $C = T } 1' "$states" > "$f"
      path_case "$column row $row '$tok'" "$f"
    done
  done
done
group_end

group_start "path options with a hostile value"
for opt in --spacing-mm --tolerance-mm --outlier-mm --corner-deg --smooth-mm --speed-mm-s --accel-mm-s2; do
  for tok in nan inf -1 1e308 0; do
    path_case "$opt $tok" "$states" "$opt" "$tok"
  done
done
for tok in "nan,0,0,0,0,0" "0,0,0,inf,0,0" "1e308,0,0,0,0,0"; do
  path_case "--ur-base $tok" "$states" --ur-base "$tok"
  path_case "--tcp $tok" "$states" --tcp "$tok"
done
group_end

group_start "configs with a hostile number (run, calibrate-tip)"
for edit in "s/dz_mm: 600/dz_mm: .nan/" "s/gain_per_s: 1.5/gain_per_s: .inf/" "s/max_linear_mm_s: 100/max_linear_mm_s: 1e400/" \
            "s/period_s: 0.028/period_s: -0.028/" "s/au: 1400.0/au: nan/" "s/b: 100.0/b: -.inf/" \
            "s/noise_sigma: 2.0/noise_sigma: 1e308/" "s/fTc: \[0, 0, 120/fTc: [0, .nan, 120/"; do
  for config in configs/sim_trapezium.yaml configs/sim_calibrate_tip.yaml; do
    sed "$edit" "$config" > "$work/bad.yaml"
    cmp -s "$config" "$work/bad.yaml" && continue  # the key is not in this config
    out=$work/out
    mkdir -p "$out"
    case $config in
      *calibrate_tip*) run_case "$config: $edit" "$bin" calibrate-tip --config "$work/bad.yaml" --out "$out" --quiet ;;
      *) run_case "$config: $edit" "$bin" run --config "$work/bad.yaml" --out "$out" --quiet ;;
    esac
  done
done
group_end

if [ -d "$corpus" ] && [ -n "$(ls -A "$corpus")" ]; then
  group_start "fuzz corpus ($(basename "$corpus"))"
  for f in "$corpus"/*; do path_case "$f" "$f"; done
  group_end
else
  echo "fuzz corpus: $corpus not there (scripts/fuzz_inputs.sh makes it): SKIPPED"
fi
printf '\r' >&2

if [ "$found_total" -gt 0 ]; then
  echo "nonfinite_sweep: $found_total non-finite numbers in the files written from $inputs_total inputs:"
  cat "$findings"
  exit 1
fi
echo "nonfinite_sweep: 0 non-finite numbers in $files_total files written from $inputs_total inputs"
