#!/usr/bin/env bash
# Installs every build and test dependency of DeCoBench from Debian 12 packages.
# Non-interactive and idempotent: a second run only checks that the packages are present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libmujoco-dev libqhull-dev
  libeigen3-dev
  # OMPL's CMake config names the Boost libraries and ODE it was built with
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libfcl-dev liboctomap-dev libccd-dev
  libassimp-dev
  libosmesa6-dev
  libyaml-cpp-dev
  wordnet-base  # the symbolic planner's lexicon: morphology, synonyms, hypernyms
  libgtest-dev libgmock-dev libbenchmark-dev
  libhdf5-dev
  libpng-dev zlib1g-dev
  ffmpeg  # rollout videos (--video of eval, generate, replay): H.264 encoding, ffprobe in tests
  nlohmann-json3-dev libcli11-dev libfmt-dev
  libmsgpack-cxx-dev libboost-dev libcurl4-openssl-dev libssl-dev
  python3 python3-numpy python3-h5py python3-msgpack python3-websockets
  # rvt2mini (scripts/python/rvt2mini): PyTorch on OpenBLAS (Debian's torch links the generic
  # libblas.so.3; without OpenBLAS every matrix product runs on the reference BLAS, ~14x slower)
  python3-torch libopenblas0-pthread python3-matplotlib
  clang-14 libfuzzer-14-dev  # the libFuzzer targets of fuzz/ (scripts/fuzz.sh)
  # scripts/slurm/ and the slurm.shards test: a single-node Slurm (slurmctld, slurmd, clients),
  # its authentication daemon, and h5diff/h5ls to compare the sharded datasets
  slurm-wlm munge hdf5-tools
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup.sh: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup.sh: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup.sh: done"
