#!/usr/bin/env bash
# Installs the Debian 12 packages HumanPT builds with (as root). Installs only what is missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libopencv-dev libvisp-dev libceres-dev libode-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev cppzmq-dev libzmq3-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev
  # tests: CSV files load in pandas and numpy with default arguments (SKIPPED without them)
  python3-pandas python3-numpy
  # the operator's window (humanpt gui): Qt 6 Widgets and Qt Test; never Qt 5 (docs/operator.md)
  qt6-base-dev
  # real footage and photographs for the detector and calibration tests (ViSP-images/mire-2, grid36;
  # OpenCV's left/right chessboards); the tests say SKIPPED without them
  opencv-doc visp-images-data
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages already installed"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "deps: missing packages: ${missing[*]}" >&2
  echo "deps: run as root (or with sudo) to install them" >&2
  exit 1
fi
echo "deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
