#!/usr/bin/env bash
# Install dependencies, configure and build Release, run the default test suite (every test not
# labelled `long`: the ctest preset `release`).
# Usage: scripts/test.sh [--long] [extra ctest args]
#   --long   run the long-labelled tests too (the ctest preset `release-long`; they take long)
#   any other argument goes to ctest, e.g. scripts/test.sh -R Study or scripts/test.sh --long -L long
set -euo pipefail
cd "$(dirname "$0")/.."
preset=release
args=()
for a in "$@"; do
  if [[ "$a" == --long ]]; then
    preset=release-long
  else
    args+=("$a")
  fi
done
bash scripts/install-deps.sh
cmake --preset release -G Ninja >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset "$preset" -j "$(nproc)" "${args[@]}"
