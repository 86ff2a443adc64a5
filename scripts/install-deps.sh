#!/usr/bin/env bash
# Installs the Debian 12 packages ldy needs, only those that are missing.
# Idempotent: a second run installs nothing and does not touch apt's lists.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache
  libembree-dev libopenimageio-dev
  libopencv-dev libopencv-contrib-dev
  libeigen3-dev libtbb-dev libyaml-cpp-dev nlohmann-json3-dev libpugixml-dev
  libcli11-dev libspdlog-dev librandom123-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev libonnx-dev libprotobuf-dev protobuf-compiler
  libapriltag-dev
  python3
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
