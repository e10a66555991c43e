#!/usr/bin/env bash
# Installs the Debian 12 packages Tessera needs. Idempotent, and silent when all are there.
# Usage: scripts/install-deps.sh [sanitize]
set -euo pipefail

packages=(
  cmake ninja-build g++ mold pkg-config git
  libeigen3-dev libopencv-dev libpcl-dev libsqlite3-dev libpng-dev libhdf5-dev hdf5-tools libdeflate-dev
  qt6-base-dev qt6-charts-dev libqt6opengl6-dev libgl-dev
  libcli11-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth python3-numpy python3-h5py
  slurm-wlm munge  # sharded jobs on a cluster; a one-node Slurm for its test (docs/scaling.md)
)
# `install-deps.sh sanitize`: also clang-16 with libFuzzer, for the sanitize preset (Debian's
# clang-14 cannot compile the tree).
if [ "${1:-}" = sanitize ]; then
  packages+=(clang-16 libclang-rt-16-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run as root (or: sudo $0)" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
