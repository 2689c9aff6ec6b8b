#!/usr/bin/env bash
# Install dependencies, configure and build Release, run the whole default test suite.
# Usage: scripts/test.sh [extra ctest args]   (set SANDGLASS_TEST_LABELS=long to run long tests too)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release -G Ninja >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release -j "$(nproc)" "$@"
