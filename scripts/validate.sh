#!/usr/bin/env bash
# Rerun every example and the default gravity study on the current build, then write the table of
# their results (docs/validation.md, and its data docs/data/validation.json) from each run's own
# output files (summary.json, study.json, the CSVs); no number is copied by hand.
#
# Usage: scripts/validate.sh [--quick] [--only NAME,NAME] [--out DIR] [--threads N]
#                            [--bin PATH] [--doc FILE] [--note TEXT] [--estimate]
#   --quick      skip the slowest (the default study); its rows are kept from the previous
#                table, with their own date and commit
#   --only LIST  run only these examples (names as in the table; --estimate lists them)
#   --out DIR    where the runs go (default out/validate); each example's folder is emptied first
#   --threads N  threads per run, workers of the study (default 1: one core, the setting of a
#                study run; a second core stays free for whatever else the machine does)
#   --bin PATH   the engine (default build/release/sandglass, built beforehand: scripts/test.sh
#                or `cmake --build --preset release`); its Python module is PATH's python/. Both
#                are copied into DIR first, so a rebuild during the run does not reach it
#   --doc FILE   the page to write (default docs/validation.md; the data beside it in
#                docs/data/validation.json when FILE is the default, else FILE's .json)
#   --note TEXT  a line for the page about what else ran on the machine
#   --estimate   print the examples to run and the expected time (from the last table), run nothing
# Exit status: 0 when every run completed and every result was read; 1 otherwise (the table is
# still written, the failed rows say why); 2 bad arguments.
set -uo pipefail
cd "$(dirname "$0")/.."

out=out/validate
threads=1
bin=build/release/sandglass
doc=docs/validation.md
note=""
quick=0
only=""
estimate=0
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --only) only="${2:?--only needs a list}"; shift ;;
    --out) out="${2:?--out needs a directory}"; shift ;;
    --threads) threads="${2:?--threads needs a number}"; shift ;;
    --bin) bin="${2:?--bin needs a path}"; shift ;;
    --doc) doc="${2:?--doc needs a file}"; shift ;;
    --note) note="${2:?--note needs a text}"; shift ;;
    --estimate) estimate=1 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "validate.sh: unknown argument '$1' (--help)" >&2; exit 2 ;;
  esac
  shift
done
if [ "$doc" = docs/validation.md ]; then data=docs/data/validation.json; else data="${doc%.*}.json"; fi
py=/usr/bin/python3
[ -x "$py" ] || py=python3
helper=(scripts/validate_table.py --doc "$doc" --data "$data" --out "$out")

# the examples, fastest first: name and command (ENGINE, OUTDIR, THREADS, PYMOD filled in below)
names=(pour insert python-taps python-hourglass hourglass hourglass-scenario repose
       min_bulk_density direct_shear study)
slow=" study "
command_of() {
  case "$1" in
    pour|insert|hourglass|hourglass-scenario|repose|min_bulk_density|direct_shear)
      echo "\"$engine_bin\" run examples/$1/$1.yaml --out \"$2\" --threads $threads --quiet" ;;
    python-taps)
      echo "PYTHONPATH=\"$pymod\" $py examples/python/tap_density.py --out \"$2\" --threads $threads" ;;
    python-hourglass)
      echo "PYTHONPATH=\"$pymod\" $py examples/python/hourglass_two_levels.py --out \"$2\" --threads $threads" ;;
    study)
      echo "\"$engine_bin\" study examples/study/study.yaml --out \"$2\" --workers $threads --quiet" ;;
  esac
}

selected=()
for n in "${names[@]}"; do
  if [ -n "$only" ]; then
    [[ ",$only," == *",$n,"* ]] && selected+=("$n")
  elif [ "$quick" -eq 1 ] && [[ "$slow" == *" $n "* ]]; then
    continue
  else
    selected+=("$n")
  fi
done
if [ -n "$only" ]; then
  for n in ${only//,/ }; do
    [[ " ${names[*]} " == *" $n "* ]] || { echo "validate.sh: no example '$n' (${names[*]})" >&2; exit 2; }
  done
fi
[ "${#selected[@]}" -gt 0 ] || { echo "validate.sh: nothing selected" >&2; exit 2; }

"$py" "${helper[@]}" --estimate "${selected[@]}" || exit 2
[ "$estimate" -eq 1 ] && exit 0

[ -x "$bin" ] || { echo "validate.sh: no engine at $bin (build it: scripts/test.sh)" >&2; exit 2; }
mkdir -p "$out"
# a private copy of the engine and its Python module (a study starts its runs from its own path)
rm -rf -- "$out/bin" "$out/python"
mkdir -p "$out/bin"
cp "$bin" "$out/bin/sandglass" || exit 2
if [ -d "$(dirname "$bin")/python/sandglass" ]; then
  mkdir -p "$out/python" && cp -r "$(dirname "$bin")/python/sandglass" "$out/python/" || exit 2
fi
engine_bin="$(cd "$out/bin" && pwd)/sandglass"
pymod="$(cd "$out" && pwd)/python"
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then commit="$commit+dirty"; fi
version_h="$(dirname "$bin")/src/sandglass/generated/sandglass/version.hpp"
engine="$(sed -n 's/.*kVersion = "\(.*\)";/\1/p' "$version_h" 2>/dev/null)"
cpu="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
machine="$(uname -m), ${cpu:-unknown CPU}, $(nproc) cores"
run_id="$(date -u +%Y%m%dT%H%M%SZ)"
{
  echo "run_id=$run_id"
  echo "date=$(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "machine=$machine"
  echo "commit=$commit"
  echo "engine=${engine:-unknown}"
  echo "threads=$threads"
  echo "bin=$bin"
  echo "engine_bin=$engine_bin"
  echo "note=$note"
  echo "selected=${selected[*]}"
} >"$out/run.env"

done_names=()
status=0
for n in "${selected[@]}"; do
  dir="$out/$n"
  rm -rf -- "$dir" "$out/$n.status"
  mkdir -p "$dir"
  cmd="$(command_of "$n" "$dir")"
  echo "== $n: $cmd"
  load0="$(cut -d' ' -f1 /proc/loadavg)"
  date0="$(date -u '+%Y-%m-%d %H:%M UTC')"
  t0="$(date +%s.%N)"
  bash -c "$cmd" >"$dir.log" 2>&1
  rc=$?
  t1="$(date +%s.%N)"
  load1="$(cut -d' ' -f1 /proc/loadavg)"
  printf 'rc=%s\nwall=%s\ndate=%s\nload_start=%s\nload_end=%s\ncommand=%s\n' "$rc" \
    "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')" "$date0" "$load0" "$load1" "$cmd" >"$out/$n.status"
  if [ "$rc" -ne 0 ]; then echo "   failed (exit $rc): see $dir.log" >&2; tail -3 "$dir.log" >&2; fi
  echo "   $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.0f", b - a }') s"
  done_names+=("$n")
  # the page after every example, so a run stopped part way leaves the rows it has
  "$py" "${helper[@]}" --write "${done_names[@]}" >"$out/table.log" 2>&1
  status=$?
done
cat "$out/table.log"
exit "$status"
