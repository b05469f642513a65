#!/usr/bin/env bash
# Installs the Debian 12 packages boneless needs (see ../shared/ENVIRONMENT.md). Skips apt
# entirely when everything is already installed, so a second run costs nothing.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libtinygltf-dev nlohmann-json3-dev libcli11-dev libstb-dev
  libsuitesparse-dev libopenblas0-pthread libtbb-dev
  libglfw3-dev libvulkan-dev mesa-vulkan-drivers glslang-tools glslang-dev libglm-dev
  libx11-dev libxext-dev
  vulkan-tools vulkan-validationlayers xvfb xauth ffmpeg
  libgtest-dev libgmock-dev libbenchmark-dev libcgal-dev
  libdraco-dev pybind11-dev python3-dev python3-numpy clang libclang-rt-14-dev blender
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
