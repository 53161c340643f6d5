#!/usr/bin/env bash
# Installs the Debian packages the hTetro stack needs (host build, tests, AVR
# firmware, simavr harness, plots). Safe to run twice: apt-get skips what is there.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PACKAGES=(
  cmake ninja-build g++ make pkg-config
  libeigen3-dev googletest libgtest-dev libgmock-dev
  gcc-avr avr-libc binutils-avr avrdude
  simavr libsimavr-dev libelf-dev
  python3-matplotlib python3-numpy
  libtomlplusplus-dev libcli11-dev
  clang libclang-rt-14-dev clang-format clang-tidy
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
