#!/usr/bin/env bash
# Side by side with the peers on their silo discharge (../shared/peers/CASE.md), in one invocation:
# LIGGGHTS (and LAMMPS where installed) through ../shared/peers/run-peers.sh, and sandglass
# (build/release/bench/sandglass_discharge, which runs bench/peer-discharge/discharge_N.yaml),
# alternately, repeated; the best of each code per configuration is compared.
#   usage: bench/compare-peers.sh            (from anywhere, after a release build)
#   COMPARE_REPS=2                  repetitions of the whole interleaved round
#   COMPARE_CONFIGS="5000:1 5000:2 50000:2"   N:cores
#   COMPARE_LAMMPS=1                also LAMMPS (when `lmp` is installed); 0 skips it
#   COMPARE_QUICK=1                 1/10 of the steps for every code (1,000 closed + 2,900 or 700
#                                   open), as PEERS_QUICK=1 does for the peers
#   COMPARE_OUT=bench/results/compare-<date>.txt
# Two throughputs per run: particle-steps per second of the timed loop (wall clock, what the
# peers report), and particle-steps per CPU second of the whole process (user + system, all
# ranks or threads; for the peers less the CPU of run-peers.sh's single-contact check, measured
# once). On a machine shared with other work the wall-clock figure follows the load; the CPU
# figure much less so, but it cannot show parallel speed-up (only its cost).
# Needs: bench/install-peers.sh (LIGGGHTS, LAMMPS, Open MPI from Debian) and a release build.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PEERS=${PEERS_DIR:-$ROOT/../shared/peers}
SG=${SANDGLASS_DISCHARGE:-$ROOT/build/release/bench/sandglass_discharge}
REPS=${COMPARE_REPS:-2}
CONFIGS=${COMPARE_CONFIGS:-"5000:1 5000:2 50000:2"}
LAMMPS=${COMPARE_LAMMPS:-1}
QUICK=${COMPARE_QUICK:-0}
command -v lmp >/dev/null || LAMMPS=0
OUT=${COMPARE_OUT:-$ROOT/bench/results/compare-$(date -u +%Y%m%d-%H%M).txt}
[ -x "$SG" ] || { echo "no $SG: cmake --preset release && cmake --build --preset release" >&2; exit 1; }
command -v liggghts >/dev/null || { echo "no liggghts: bash bench/install-peers.sh" >&2; exit 1; }
[ -f "$PEERS/run-peers.sh" ] || { echo "no $PEERS/run-peers.sh" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "no /usr/bin/time: apt-get install -y time" >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/sg-compare.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$(dirname "$OUT")"
exec > >(tee "$OUT") 2>&1
declare -A SGSTEPS=([5000]=30000 [50000]=8000)
[ "$QUICK" = 1 ] && SGSTEPS=([5000]=3900 [50000]=1700)
echo "# compare-peers $(date -u +%FT%TZ), sandglass $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')"
echo "# cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //') x$(nproc)"
echo "# load before: $(cut -d' ' -f1-3 /proc/loadavg)   reps: $REPS   configs: $CONFIGS   quick: $QUICK"
echo "# dt = 1e-5 s and neighbour skin 0.75 mm for every code"

cpu_of() { awk '{printf "%.3f\n", $1 + $2}' "$1"; }  # /usr/bin/time -f "%U %S" output
peers_env() { echo PEERS_WORK="$WORK/peers" PEERS_QUICK="$QUICK"; }
# CPU of the single-contact check that run-peers.sh runs first, every time (no sizes: check only)
env $(peers_env) PEERS_SIZES=" " /usr/bin/time -f "%U %S" -o "$WORK/check.time" \
  bash "$PEERS/run-peers.sh" > "$WORK/check.log" 2>&1 || true
CHECK_CPU=$(cpu_of "$WORK/check.time")
echo "# CPU of run-peers.sh's contact check, subtracted from each peer run: $CHECK_CPU s"

declare -A BEST BESTCPU
best() {  # best ARRAY KEY VALUE: keep the largest
  local -n a=$1
  local k=$2 v=$3
  [ -n "$v" ] || return 0
  if [ -z "${a[$k]:-}" ] || awk -v x="$v" -v y="${a[$k]}" 'BEGIN{exit !(x>y)}'; then a[$k]=$v; fi
}
peer() {  # peer CODE N CORES: one run; sets RATE (loop) and RATECPU
  local code=$1 n=$2 r=$3 line cpu ps
  line=$(env $(peers_env) PEERS_CODES="$code" PEERS_SIZES="$n" PEERS_RANKS="$r" \
         /usr/bin/time -f "%U %S" -o "$WORK/run.time" bash "$PEERS/run-peers.sh" 2>&1 |
         grep -E "^$code +.*N=$n +ranks=$r " | tail -1) || true
  cpu=$(awk -v c="$(cpu_of "$WORK/run.time")" -v k="$CHECK_CPU" 'BEGIN{printf "%.3f", c - k}')
  RATE=$(echo "$line" | sed -n 's/.* \([0-9.e+]*\) particle-steps\/s (loop).*/\1/p')
  local loop; loop=$(echo "$line" | sed -n 's/.*loop= *\([0-9.]*\) s.*/\1/p')
  ps=$(awk -v r="$RATE" -v l="$loop" 'BEGIN{if (r != "" && l != "") printf "%.6g", r * l}')
  RATECPU=$(awk -v p="$ps" -v c="$cpu" 'BEGIN{if (p != "" && c > 0) printf "%.6g", p / c}')
  echo "  $line | cpu ${cpu} s -> ${RATECPU:-?} particle-steps/CPU-s"
}
sandglass() {  # sandglass N CORES: one run; sets RATE and RATECPU
  local n=$1 r=$2 line cpu
  line=$(OMP_PROC_BIND=true /usr/bin/time -f "%U %S" -o "$WORK/run.time" "$SG" "$n" "$r" \
         "${SGSTEPS[$n]}" 2>/dev/null | tail -1) || true
  cpu=$(cpu_of "$WORK/run.time")
  RATE=$(echo "$line" | awk -F'|' '{gsub(/ /, "", $7); if ($7 != "") printf "%.6g", $7 * 1e6}')
  local loop; loop=$(echo "$line" | awk -F'|' '{gsub(/ /, "", $6); print $6}')
  RATECPU=$(awk -v r="$RATE" -v l="$loop" -v c="$cpu" 'BEGIN{if (r != "" && c > 0) printf "%.6g", r * l / c}')
  echo "  $line cpu ${cpu} s -> ${RATECPU:-?} particle-steps/CPU-s"
}
for rep in $(seq 1 "$REPS"); do
  for cfg in $CONFIGS; do
    n=${cfg%%:*}; r=${cfg##*:}
    echo "## round $rep, N=$n, $r cores, load $(cut -d' ' -f1 /proc/loadavg)"
    codes="liggghts sandglass"; [ "$LAMMPS" = 1 ] && codes="$codes lammps"
    for code in $codes; do
      if [ "$code" = sandglass ]; then sandglass "$n" "$r"; else peer "$code" "$n" "$r"; fi
      best BEST "$code:$n:$r" "$RATE"
      best BESTCPU "$code:$n:$r" "$RATECPU"
    done
  done
done
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "Best of $REPS per code, particle-steps per second of the timed loop (wall clock) and per CPU"
echo "second of the process (in brackets); dt = 1e-5 s for all:"
echo
echo "| N | cores | LIGGGHTS | LAMMPS | sandglass | sandglass / LIGGGHTS |"
echo "|---|---|---|---|---|---|"
for cfg in $CONFIGS; do
  n=${cfg%%:*}; r=${cfg##*:}
  awk -v n="$n" -v r="$r" -v l="${BEST[liggghts:$n:$r]:-0}" -v m="${BEST[lammps:$n:$r]:-0}" \
      -v s="${BEST[sandglass:$n:$r]:-0}" -v lc="${BESTCPU[liggghts:$n:$r]:-0}" \
      -v mc="${BESTCPU[lammps:$n:$r]:-0}" -v sc="${BESTCPU[sandglass:$n:$r]:-0}" 'BEGIN{
    printf "| %d | %d | %.3g (%.3g) | %s | %.3g (%.3g) | %.2f (%.2f) |\n", n, r, l, lc,
      (m > 0 ? sprintf("%.3g (%.3g)", m, mc) : "-"), s, sc, (l > 0 ? s / l : 0), (lc > 0 ? sc / lc : 0) }'
done
