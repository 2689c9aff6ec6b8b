#!/usr/bin/env bash
# Times the hourglass example (examples/hourglass: 2,550 beads, flip then discharge, mesh walls)
# with the real `sandglass run` and prints its wall time and particle-steps per second from
# summary.json, with the machine's load. Output beside the other results in bench/results/.
#   usage: bench/hourglass.sh [threads]        (default 2; after a release build)
#   HOURGLASS_END=1.65   end time in s (shorter for a quick look: the flip ends at 0.65 s)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SG=${SANDGLASS:-$ROOT/build/release/sandglass}
THREADS=${1:-2}
END=${HOURGLASS_END:-1.65}
[ -x "$SG" ] || { echo "no $SG: cmake --preset release && cmake --build --preset release" >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sg-hourglass.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
# the example, with outputs off (they are not what is timed) and the end time as asked
sed -e "s/^time: {end: [0-9.]*/time: {end: $END/" -e 's/particles_csv: true/particles_csv: false/' \
    -e 's/vtk: true/vtk: false/' "$ROOT/examples/hourglass/hourglass.yaml" > "$WORK/hourglass.yaml"
load0=$(cut -d' ' -f1-3 /proc/loadavg)
/usr/bin/time -f "%e %U %S" -o "$WORK/time" "$SG" run "$WORK/hourglass.yaml" --threads "$THREADS" \
  --out "$WORK/out" --quiet > "$WORK/log" 2>&1 || { cat "$WORK/log"; exit 1; }
python3 - "$WORK/out/summary.json" "$WORK/time" "$THREADS" "$load0" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall, user, sys_ = (float(x) for x in open(sys.argv[2]).read().split())
print("hourglass: %d particles, %d steps of %.3g s to t = %.3g s, %s threads: wall %.1f s (process), "
      "loop %.1f s, %.3g particle-steps/s, CPU %.1f s, %d neighbour rebuilds; load %s -> %s"
      % (s["n_particles"], s["steps"], s["time_step"], s["simulated_time"], sys.argv[3], wall,
         s["wall_seconds"], s["particle_steps_per_second"], user + sys_, s["neighbor_rebuilds"],
         sys.argv[4], sys.argv[5]))
PY
