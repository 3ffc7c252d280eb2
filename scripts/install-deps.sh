#!/usr/bin/env bash
# Install the Debian packages Scanplane needs, only those missing.
# Runs as root or through sudo; safe to run again.
set -euo pipefail
PKGS="build-essential cmake pkg-config libfyaml-dev libpng-dev zlib1g-dev libassimp-dev
      libfftw3-dev libgif-dev libcerf-dev glmark2-data assimp-testmodels python3
      python3-numpy python3-pytest groff-base chromium
      clang-14 libclang-rt-14-dev libomp-14-dev libopenmpi-dev openmpi-bin"
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing="$missing $p"
done
if [ -n "$missing" ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "installing:$missing" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing >/dev/null
fi
