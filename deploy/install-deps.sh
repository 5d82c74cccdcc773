#!/usr/bin/env bash
# Installs every package graindem needs to build, test and benchmark, with apt-get (Debian 12).
# Idempotent: packages already installed are left alone, and apt-get runs only when needed.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libhdf5-dev hdf5-tools
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libspdlog-dev libssl-dev
  liggghts openmpi-bin
  libtiff-dev libcpp-httplib-dev
  gnuplot-nox chromium python3-h5py python3-numpy
  python3-jsonschema python3-yaml openssl util-linux
  python3-grpcio python3-protobuf python3-pandas python3-pytest python3-matplotlib
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
