#!/usr/bin/env bash
# Keep a study's finished runs in git, small: OUT/runs/KEY/summary.json of every run that ended
# (completed or failed) copied to DEST/runs/KEY/summary.json (about 1.5 kB each; the outputs stay
# out of git). A later checkout resumes the study from them: a run whose summary.json is there is
# not run again (study/executor.hpp), so
#   mkdir -p OUT && cp -r DEST/runs OUT/ && sandglass study STUDY.yaml --out OUT
# runs only what is missing, and scripts/convergence.py DEST reads them as they are.
# With a third argument, a study's results.csv, only the runs it names (its `key` column) are kept:
# for an OUT whose runs/ was seeded with another study's runs.
# Usage: scripts/keep-runs.sh OUT DEST [RESULTS_CSV]
set -euo pipefail
out="$1"; dest="$2"; only="${3:-}"
keys=""
if [ -n "$only" ]; then
  col="$(head -1 "$only" | tr ',' '\n' | grep -n '^key$' | cut -d: -f1 || true)"
  [ -n "$col" ] || { echo "keep-runs: $only has no key column" >&2; exit 2; }
  keys="$(tail -n +2 "$only" | cut -d, -f"$col" | sort -u)"
fi
n=0
for s in "$out"/runs/*/summary.json; do
  [ -f "$s" ] || continue
  if [ -n "$only" ]; then
    grep -qx "$(basename "$(dirname "$s")")" <<<"$keys" || continue
  fi
  grep -q '"status": "\(completed\|failed\)"' "$s" || continue
  key="$(basename "$(dirname "$s")")"
  mkdir -p "$dest/runs/$key"
  cp "$s" "$dest/runs/$key/summary.json"
  # the case's adhesion line and the seed, which scripts/convergence.py reads from case.yaml
  grep -m1 "adhesion: {" "$(dirname "$s")/case.yaml" > "$dest/runs/$key/case.yaml" || true
  n=$((n + 1))
done
echo "keep-runs: $n finished runs of $out kept in $dest/runs"
