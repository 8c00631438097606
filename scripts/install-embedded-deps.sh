#!/usr/bin/env bash
# Installs the cross toolchains and emulators of `make embedded` (docs/embedded.md) from Debian 12
# packages. Kept apart from install-deps.sh because only the embedded build needs them (~1 GiB).
# Idempotent: when every package is already installed it does nothing.
set -euo pipefail

packages=(
  gcc-arm-none-eabi                # Cortex-M compiler, binutils (arm-none-eabi-size)
  libnewlib-arm-none-eabi          # the C library of the microcontroller build, rdimon semihosting
  libstdc++-arm-none-eabi-newlib   # C++ headers (<cmath>, <array>, <type_traits>) for Eigen
  qemu-system-arm                  # the MPS2-AN500 Cortex-M7 board
  g++-aarch64-linux-gnu            # the single-board-computer build (static)
  qemu-user                        # qemu-aarch64, and its TCG plugin API
  libeigen3-dev                    # Eigen, header-only, used by both cross builds
  g++ python3                      # the host's trace (record_trace.cpp) and the driver (run_embedded.py)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-embedded-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
