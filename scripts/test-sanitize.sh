#!/usr/bin/env bash
# Build the unit and physics tests with AddressSanitizer + UndefinedBehaviorSanitizer and run them.
# The preset `asan` compiles -O2 -g1: line tables only, which is what the sanitizers' stack traces
# use; full -g's variable tracking over the contact kernels' inlined instantiations made their
# translation units (integrate/step.cpp, the batch and vector-level tests) 4 to 5 times slower to
# compile (step.cpp: about 3 CPU-minutes against more than 12).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset asan -G Ninja >/dev/null
cmake --build --preset asan -j "$(nproc)"
ctest --preset asan -j "$(nproc)" "$@"
