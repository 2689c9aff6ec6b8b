#!/usr/bin/env bash
# Build the libFuzzer targets with clang and run each for SECONDS (default 60) from its committed
# corpus (fuzz/corpus/<target>/, copied so the committed corpus stays as it is). A crash leaves
# its input in build/fuzz/artifacts/ and fails this script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
bash scripts/install-deps.sh
cmake --preset fuzz -G Ninja >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
mkdir -p build/fuzz/artifacts
for target in $(ls fuzz/corpus); do
  work="build/fuzz/corpus-$target"
  rm -rf "$work" && cp -r "fuzz/corpus/$target" "$work"
  echo "fuzz: $target for ${seconds}s"
  "build/fuzz/fuzz/${target}_fuzz" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -max_len=16384 -artifact_prefix=build/fuzz/artifacts/ "$work" 2>&1 | tail -n 3
done
