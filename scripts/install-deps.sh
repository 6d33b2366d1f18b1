#!/usr/bin/env bash
# Installs every Debian 12 package ompl_grasp needs, idempotently: does nothing when all are
# present, runs `apt-get update` only when something is missing. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libompl-dev ompl-demos
  libeigen3-dev libfcl-dev libccd-dev
  liburdfdom-dev liburdfdom-tools
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  coinor-libclp-dev libqhull-dev libyaml-cpp-dev libassimp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev
  libmujoco-dev libjs-three chromium
  python3 python3-matplotlib sqlite3
  python3-dev pybind11-dev python3-numpy python3-distributed python3-pytest
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
