#!/usr/bin/env bash
# Installs the Debian 12 packages ldy needs, only those that are missing.
# Idempotent: a second run installs nothing and does not touch apt's lists.
set -euo pipefail

# Each line says who needs it. libopenimageio-dev's CMake config names
# /usr/bin/iconvert, which only openimageio-tools ships (a Recommends, and apt
# runs here with --no-install-recommends): without it `cmake` stops.
packages=(
  build-essential cmake pkg-config ccache                        # the build
  libembree-dev libopenimageio-dev openimageio-tools             # render/
  libopencv-dev libopencv-contrib-dev                            # tracker/, video, baselines
  libeigen3-dev libtbb-dev libyaml-cpp-dev nlohmann-json3-dev libpugixml-dev
  libcli11-dev libspdlog-dev librandom123-dev
  libtorch-dev libonnx-dev libprotobuf-dev protobuf-compiler     # training/, export
  libapriltag-dev                                                # the AprilTag baseline
  libgtest-dev libgmock-dev                                      # the tests
  libbenchmark-dev                                               # bench/ (optional: skipped without it)
  python3 python3-torchvision                                    # tests: the real VOC/COCO readers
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
