#!/usr/bin/env bash
# Installs the dependencies, builds graindem and runs the main job on built-in defaults:
# starts graindemd, submits a direct shear test on the defaults (the paper's specimen: 18.29 g of
# 1–2 mm sand spheres in a 25 × 25 mm box, frictionless consolidation to 50 kPa, μ = 0.4, sheared
# at constant normal stress to 20%), watches it, fetches the result, prints the friction figures
# and writes the report with its plots. One knob differs from the paper: 40 mm/s instead of
# 1 mm/s (inertial number ≈ 7e-4, still quasi-static — results converge below 1e-3,
# docs/performance.md; 40× less time).
set -euo pipefail
cd "$(dirname "$0")/.."
deploy/install-deps.sh
deploy/build.sh build

data=quickstart-data
rm -rf "$data"
mkdir -p "$data"
./build/graindemd --data-dir "$data" --listen 127.0.0.1:0 --port-file "$data/port" \
  > "$data/graindemd.log" 2>&1 &
server_pid=$!
trap 'kill -TERM "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -s "$data/port" ] && break; sleep 0.1; done
[ -s "$data/port" ] || { cat "$data/graindemd.log"; echo "graindemd did not start" >&2; exit 1; }
server="127.0.0.1:$(cat "$data/port")"
echo "graindemd listening on $server (log: $data/graindemd.log)"

echo "main job: a direct shear test of 5001 spheres, about 193000 time steps: about 3 min on an" \
  "idle 2-core machine; the line below shows the stage, its figures, the steps and the time left"
./build/graindem submit --shear-test --job-id quickstart-shear --shear-velocity 0.04 \
  --server "$server" --watch
./build/graindem fetch jobs/quickstart-shear -o shear_test.h5 --server "$server"
./build/graindem status jobs/quickstart-shear --server "$server"
./build/graindem report shear_test.h5 -o report
echo "report: $(pwd)/report/index.html"
