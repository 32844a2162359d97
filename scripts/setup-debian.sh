#!/usr/bin/env bash
# Installs the Debian 12 packages fracture needs, only those that are missing.
# Runs apt-get as root directly, otherwise through sudo. Safe to run repeatedly.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsuitesparse-dev libopenblas0-pthread
  libopenvdb-dev libtbb-dev libboost-iostreams-dev
  libtinyobjloader-dev libqhull-dev libnanoflann-dev libcli11-dev libstb-dev libtinygltf-dev zlib1g-dev
  libbullet-dev libode-dev catch2 voro++-dev
  python3-matplotlib
  clang libclang-rt-14-dev clang-format
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}" </dev/null
