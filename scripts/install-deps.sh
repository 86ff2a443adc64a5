#!/usr/bin/env bash
# Installs the Debian 12 packages ldy needs, only those that are missing.
# --cluster adds those of the cluster tests (below), --fuzz those of
# scripts/fuzz.sh.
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
# --cluster (README's test command, .ci/run): what the cluster scripts' tests
# need, a one-node Slurm cluster and the Kubernetes API's models
# (tests/cluster/). Without it those two tests report themselves skipped, and
# no daemon package lands on a machine that only generates and tracks.
for arg in "$@"; do
  case $arg in
    --cluster) packages+=(slurmctld slurmd slurm-client munge python3-kubernetes) ;;
    --fuzz) packages+=(clang-14 libclang-rt-14-dev) ;;  # scripts/fuzz.sh: clang's libFuzzer and sanitizers
    *) echo "usage: $0 [--cluster] [--fuzz]" >&2; exit 2 ;;
  esac
done
# onnxruntime, the ONNX reader the tests check the exported model with, is no
# Debian package: it comes from the npm registry (onnxruntime-node, CPU build
# inside the package; --ignore-scripts skips its optional GPU download) into
# .deps/onnxruntime. Node and npm come from Debian when missing.
onnxruntime_version=1.30.0
onnxruntime_dir="$(cd "$(dirname "$0")/.." && pwd)/.deps/onnxruntime"
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

install_onnxruntime() {
  if [ -f "$onnxruntime_dir/node_modules/onnxruntime-node/package.json" ] &&
     grep -q "\"version\": \"$onnxruntime_version\"" "$onnxruntime_dir/node_modules/onnxruntime-node/package.json"; then
    return 0
  fi
  echo "install-deps: onnxruntime-node $onnxruntime_version from the npm registry into .deps/onnxruntime"
  mkdir -p "$onnxruntime_dir"
  if ! npm install --prefix "$onnxruntime_dir" --no-audit --no-fund --ignore-scripts \
       "onnxruntime-node@$onnxruntime_version" >"$onnxruntime_dir/npm.log" 2>&1; then
    echo "install-deps: warning: npm could not install onnxruntime-node;" \
         "the onnxruntime test will report itself skipped. The end of .deps/onnxruntime/npm.log:" >&2
    tail -n 15 "$onnxruntime_dir/npm.log" >&2 || true
  fi
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
install_onnxruntime
