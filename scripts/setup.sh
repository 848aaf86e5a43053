#!/usr/bin/env bash
# Installs the Debian packages riembez needs (idempotent: does nothing when
# they are all present). Run as root, or with sudo available.
set -euo pipefail

PACKAGES=(
  build-essential cmake
  libeigen3-dev libceres-dev libnlopt-cxx-dev libsuitesparse-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  python3-matplotlib python3-numpy python3-scipy
  pybind11-dev python3-pybind11 python3-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present" >&2
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done" >&2
