#!/usr/bin/env bash
# Side by side with the peers on their silo discharge (../shared/peers/CASE.md), in one invocation:
# LIGGGHTS (and LAMMPS where installed) through ../shared/peers/run-peers.sh, and sandglass
# (build/release/bench/sandglass_discharge, which runs bench/peer-discharge/discharge_N.yaml),
# alternately, repeated; the best of each code per configuration is compared.
#   usage: bench/compare-peers.sh            (from the repository root, after a release build)
#   COMPARE_REPS=2          repetitions of the whole interleaved round
#   COMPARE_CONFIGS="5000:1 5000:2 50000:2"   N:cores
#   COMPARE_LAMMPS=1        also LAMMPS (when `lmp` is installed); 0 skips it
#   COMPARE_OUT=bench/results/compare-<date>.txt
# Needs: bench/install-peers.sh (LIGGGHTS, LAMMPS, Open MPI from Debian) and a release build.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PEERS=${PEERS_DIR:-$ROOT/../shared/peers}
SG=${SANDGLASS_DISCHARGE:-$ROOT/build/release/bench/sandglass_discharge}
REPS=${COMPARE_REPS:-2}
CONFIGS=${COMPARE_CONFIGS:-"5000:1 5000:2 50000:2"}
LAMMPS=${COMPARE_LAMMPS:-1}
command -v lmp >/dev/null || LAMMPS=0
OUT=${COMPARE_OUT:-$ROOT/bench/results/compare-$(date -u +%Y%m%d-%H%M).txt}
[ -x "$SG" ] || { echo "no $SG: cmake --preset release && cmake --build --preset release" >&2; exit 1; }
command -v liggghts >/dev/null || { echo "no liggghts: bash bench/install-peers.sh" >&2; exit 1; }
[ -f "$PEERS/run-peers.sh" ] || { echo "no $PEERS/run-peers.sh" >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sg-compare.XXXXXX")
mkdir -p "$(dirname "$OUT")"
exec > >(tee "$OUT") 2>&1
echo "# compare-peers $(date -u +%FT%TZ), $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')"
echo "# cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') x$(nproc)"
echo "# load before: $(cut -d' ' -f1-3 /proc/loadavg)   reps: $REPS   configs: $CONFIGS"
echo "# step dt = 1e-5 s for every code; neighbour skin 0.75 mm for every code"

declare -A BEST
best() {  # best KEY VALUE: keep the largest
  local k=$1 v=$2
  if [ -z "${BEST[$k]:-}" ] || awk -v a="$v" -v b="${BEST[$k]}" 'BEGIN{exit !(a>b)}'; then BEST[$k]=$v; fi
}
peer() {  # peer CODE N CORES -> particle-steps/s (loop) on stdout
  local code=$1 n=$2 r=$3 line
  line=$(PEERS_WORK="$WORK/peers" PEERS_CODES=$code PEERS_SIZES=$n PEERS_RANKS=$r \
         bash "$PEERS/run-peers.sh" 2>&1 | grep -E "^$code +.*N=$n +ranks=$r " | tail -1) || true
  echo "$line" >&2
  echo "$line" | sed -n 's/.* \([0-9.e+]*\) particle-steps\/s (loop).*/\1/p'
}
sandglass() {  # sandglass N CORES -> particle-steps/s
  local n=$1 r=$2 line
  line=$(OMP_PROC_BIND=true "$SG" "$n" "$r" | tail -1)
  echo "$line" >&2
  echo "$line" | awk -F'|' '{gsub(/ /, "", $7); printf "%.6g\n", $7 * 1e6}'
}
for rep in $(seq 1 "$REPS"); do
  for cfg in $CONFIGS; do
    n=${cfg%%:*}; r=${cfg##*:}
    echo "## round $rep, N=$n, $r cores, load $(cut -d' ' -f1 /proc/loadavg)"
    v=$(peer liggghts "$n" "$r"); [ -n "$v" ] && best "liggghts:$n:$r" "$v"
    v=$(sandglass "$n" "$r"); [ -n "$v" ] && best "sandglass:$n:$r" "$v"
    if [ "$LAMMPS" = 1 ]; then v=$(peer lammps "$n" "$r"); [ -n "$v" ] && best "lammps:$n:$r" "$v"; fi
  done
done
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "best of $REPS, particle-steps per second over the timed loop (dt = 1e-5 s for all):"
echo
echo "| N | cores | LIGGGHTS | LAMMPS | sandglass | sandglass / LIGGGHTS |"
echo "|---|---|---|---|---|---|"
for cfg in $CONFIGS; do
  n=${cfg%%:*}; r=${cfg##*:}
  l=${BEST[liggghts:$n:$r]:-nan}; m=${BEST[lammps:$n:$r]:-nan}; s=${BEST[sandglass:$n:$r]:-nan}
  awk -v n="$n" -v r="$r" -v l="$l" -v m="$m" -v s="$s" 'BEGIN{
    printf "| %d | %d | %.3g | %s | %.3g | %.2f |\n", n, r, l,
      (m == "nan" ? "-" : sprintf("%.3g", m)), s, (l > 0 ? s / l : 0) }'
done
rm -rf "$WORK"
