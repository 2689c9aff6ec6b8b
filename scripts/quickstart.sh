#!/usr/bin/env bash
# Install dependencies, build Release, run the built-in default case (out/default/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release -G Ninja >/dev/null
cmake --build --preset release -j "$(nproc)"
./build/release/sandglass run "$@"
