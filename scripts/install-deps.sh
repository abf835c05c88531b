#!/usr/bin/env bash
# Installs everything dzbrief needs on Debian 12. Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libompl-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev libode-dev
  libeigen3-dev libcgal-dev libgdal-dev gdal-bin
  libcairo2-dev libpango1.0-dev fonts-dejavu-core zlib1g-dev
  libgtest-dev libbenchmark-dev nlohmann-json3-dev
  libhowardhinnant-date-dev tzdata libfmt-dev libcurl4-openssl-dev libcli11-dev
  clang libclang-rt-14-dev
  python3-jsonschema
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages already installed"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
