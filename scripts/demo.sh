#!/usr/bin/env bash
# Install what is missing, build, and run the whole pipeline on the built-in
# default scene (the tumbling cubes), writing into ./scanplane-out.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)"
./build/scanplane demo -o scanplane-demo
./build/scanplane render -o scanplane-out "$@"
