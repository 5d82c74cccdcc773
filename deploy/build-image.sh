#!/usr/bin/env bash
# Builds the graindemd container image from deploy/Dockerfile (multi-stage, Debian 12).
# Usage: bash deploy/build-image.sh [TAG]          (default graindem:<version from CMakeLists.txt>)
#
# The steps, for a machine with Docker or Podman (no engine runs on the development machines,
# where tests/deploy/check_dockerfile.py lints the Dockerfile instead):
#   1. docker build -f deploy/Dockerfile -t graindem:0.1.0 .        (from the repository root;
#      the build stage compiles graindemd, graindem and graindem-health without tests; never
#      run here, so its duration is not measured)
#   2. docker run --rm graindem:0.1.0 --help                         (smoke test: the flags)
#   3. docker volume create graindemd-data
#      docker run -d --name graindemd -p 127.0.0.1:50051:50051 -p 127.0.0.1:9464:9464 \
#        -v graindemd-data:/var/lib/graindemd graindem:0.1.0
#   4. docker inspect --format '{{.State.Health.Status}}' graindemd   (healthy after ~20 s)
#      graindem submit docs/examples/oblique_impact.json --server 127.0.0.1:50051 --watch
#   5. docker stop graindemd   (SIGTERM: running jobs checkpoint; they resume on the next start)
#   6. push for Kubernetes: docker tag graindem:0.1.0 REGISTRY/graindem:0.1.0 && docker push ...
#      and set the image in deploy/k8s/*.yaml.
# The image runs as uid 10001 (user graindem); the data volume must be writable by it.
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(sed -n 's/^project(graindem VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
tag=${1:-graindem:$version}
engine=""
for e in docker podman; do
  if command -v "$e" > /dev/null && "$e" info > /dev/null 2>&1; then engine=$e; break; fi
done
if [ -z "$engine" ]; then
  echo "build-image: no running container engine (docker or podman); see the steps at the top of $0" >&2
  exit 1
fi
"$engine" build -f deploy/Dockerfile -t "$tag" .
"$engine" run --rm "$tag" --help > /dev/null
echo "build-image: built $tag with $engine"
