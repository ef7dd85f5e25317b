#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs everything octoray needs to build, test and benchmark on Debian 12.
# Runs as root directly, otherwise through sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build
  liboctomap-dev octomap-tools libtbb-dev libeigen3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev libcli11-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools glslang-dev
  libpng-dev zlib1g-dev
  # optional: octoray map --grid OUT.vdb (OpenVDB), found at configure time
  libopenvdb-dev
  libopenmpi-dev openmpi-bin
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
)

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
else
  as_root=(sudo)
fi

"${as_root[@]}" apt-get update
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${packages[@]}"
