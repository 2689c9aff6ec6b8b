#!/usr/bin/env bash
# The main job in one command: install dependencies, build Release, run the default gravity
# study (the reference's Section 4 on a reduced hourglass, under 15 minutes on 2 cores) into
# out/study/ and print where its report is. Extra arguments go to `sandglass study` (e.g. a study
# file, `--out DIR`, `--workers N`). A rerun resumes: finished runs are not repeated.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release -G Ninja >/dev/null
# the engine and the Python module (the tests and benchmarks are scripts/test.sh's): a shorter
# first build; then `import sandglass` works for python3 (scripts/install-python.sh)
targets=(sandglass-cli)
if grep -q "^SANDGLASS_PYTHON_INSTALL_DIR" build/release/CMakeCache.txt; then  # module found
  targets+=(_sandglass)
fi
cmake --build --preset release -j "$(nproc)" --target "${targets[@]}"
if [ "${#targets[@]}" -gt 1 ] && [ "$(id -u)" -eq 0 ]; then bash scripts/install-python.sh; fi
./build/release/sandglass study "$@"
if [ "$#" -eq 0 ]; then
  echo "report: $(pwd)/out/study/report.html"
fi
