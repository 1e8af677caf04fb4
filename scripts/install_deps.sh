#!/usr/bin/env bash
# Installs Granum's build and test dependencies from Debian 12 packages (nothing is downloaded at configure time).
set -euo pipefail
packages=(
  build-essential cmake ninja-build   # ninja: the CI scripts' generator (scripts/test.sh)
  libeigen3-dev libboost-dev libboost-filesystem-dev libboost-math-dev
  libspdlog-dev libfmt-dev catch2 libtomlplusplus-dev nlohmann-json3-dev
  python3
  clang-14 libclang-rt-14-dev   # libFuzzer for the fuzz targets (scripts/fuzz.sh)
  libopenmpi-dev openmpi-bin    # optional MPI run farm (GRANUM_WITH_MPI, docs/scaling.md)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "granum: dependencies present"
