#!/usr/bin/env bash
# Installs the Debian packages Corrode needs to build, test and run its demo, only those missing.
# Run as root (CI and the quick start do); `apt-get update` comes first because a fresh machine
# may have no package lists.
set -euo pipefail
PACKAGES=(
  cmake make g++ pkg-config
  libembree-dev libopenmesh-dev libopenexr-dev libpng-dev zlib1g-dev libisal-dev libtbb-dev pybind11-dev libgtest-dev
  nlohmann-json3-dev
  python3-dev python3-numpy python3-pytest
  blender xvfb xauth
  debootstrap
  openexr openimageio-tools imagemagick
  clang
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm run the Khronos glTF validator (tests/gltf); any Node.js 18+ on PATH will do.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  missing+=(nodejs npm)
fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages and not root; run as root or install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
