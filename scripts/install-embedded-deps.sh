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

source "$(dirname "$0")/install-packages.sh"
install_packages install-embedded-deps "${packages[@]}"
