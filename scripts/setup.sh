#!/usr/bin/env bash
# Installs copvk's build and test dependencies from Debian 12 packages. Idempotent; run as root.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers
  glslang-tools glslang-dev spirv-tools
  libglm-dev libeigen3-dev libtinygltf-dev libopenimageio-dev libmeshoptimizer-dev
  catch2 libcli11-dev nlohmann-json3-dev
  zlib1g-dev libssl-dev python3-numpy python3-scipy python3-yaml
  clang libclang-rt-14-dev llvm-14
  slurm-wlm munge chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
