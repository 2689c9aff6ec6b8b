#!/usr/bin/env bash
# Install dependencies, build Release, run the built-in default case into out/default/ and draw
# out/default/run.png. Extra arguments go to `sandglass run` (e.g. a case file).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release -G Ninja >/dev/null
cmake --build --preset release -j "$(nproc)"
./build/release/sandglass run "$@"
if [ "$#" -eq 0 ]; then
  /usr/bin/python3 scripts/plot_run.py out/default out/default/run.png
fi
