#!/usr/bin/env bash
# Installs the dependencies, builds graindem and runs the main job on built-in defaults: a bed
# of spheres settling under gravity (paper material), written to demo.h5.
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
deploy/build.sh build
./build/graindem demo -o demo.h5
