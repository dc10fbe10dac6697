#!/usr/bin/env bash
# Installs every Debian 12 package warmstart needs to build, test and run.
# Idempotent and quiet; run as root (or with sudo). Safe to re-run.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev liblbfgspp-dev
  libembree-dev libfcl-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libtorch-dev
  nlohmann-json3-dev libcli11-dev
  libbenchmark-dev libgtest-dev libgmock-dev
  libsdformat-dev
  libpng-dev
  libassimp-dev
  clang-14 libclang-rt-14-dev
  python3 python3-matplotlib python3-pandas python3-plotly python3-numpy python3-scipy
  python3-dev python3-pybind11 pybind11-dev python3-torch python3-pytest
  chromium
  libsqlite3-dev
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
