#!/usr/bin/env bash
# Installs the Debian packages aquaform needs that are missing, and nothing else (INTERFACE.md "Set-up").
# Idempotent: a second run only checks, and takes seconds. Run as root on Debian 12.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libopencv-dev nlohmann-json3-dev libcli11-dev doctest-dev
  libglfw3-dev libimgui-dev libglm-dev libtinygltf-dev libnanoflann-dev libtinyobjloader-dev
  libopenvdb-dev libboost-iostreams-dev
  xvfb xauth
)

missing=()
for p in "${packages[@]}"; do
  if [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" != "install ok installed" ]; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}; run this script as root (or: sudo $0)" >&2
  exit 1
fi

echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
