#!/usr/bin/env bash
# Installs every Debian package hstbench needs to build, test and run.
# Idempotent: packages already installed are skipped, and apt-get is not
# called at all when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev libnlopt-cxx-dev libsundials-dev libceres-dev
  gnuplot-nox chromium poppler-utils
  clang libclang-rt-14-dev
  slurm-wlm munge
  valgrind
  libboost-math-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
