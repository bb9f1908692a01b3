#!/bin/bash
# Cost of a `stable yes` step (issue 9): the CPU style against squeeze/powerlaw/kk with 1 and 2
# threads and the CPU style on 2 MPI ranks, on the 30,000-sphere suspension of
# bench/in.kokkos-bench (n = 0.5, gapcut 0.3, about 3.6 pairs per sphere inside gapcut), against
# the plain CPU step. Loop time per step, minimum of `repeats` interleaved runs, and the solver's
# Newton and CG iterations per solve from the log. Prints figures; not a timed test.
#   bash bench/kokkos-stable-bench.sh [LMP] [repeats] [steps]     (defaults: build/lmp 3 20)
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
LMP=$(readlink -f "${1:-$root/build/lmp}")
repeats=${2:-3}
steps=${3:-20}
export LAMMPS_POTENTIALS=${LAMMPS_POTENTIALS:-$root/potentials}
export OMP_PROC_BIND=${OMP_PROC_BIND:-false}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
stable="stable yes stable_tol 1e-6 check $steps"
dt=0.01    # 100x the plain deck's step: tau_min of this scene is about 1e-4 (printed)

# name | command-line options | pair_style keywords | time step | newton | ranks
variants=(
  "cpu plain|||0.0001|on|1"
  "cpu stable||$stable|$dt|on|1"
  "kk t1 stable|-k on t 1 -sf kk|$stable|$dt|on|1"
  "kk t2 stable (half/thread, newton on)|-k on t 2 -sf kk|$stable|$dt|on|1"
  "kk t2 stable (full, newton off)|-k on t 2 -sf kk -pk kokkos neigh full newton off|$stable|$dt|off|1"
  "cpu stable, 2 MPI ranks||$stable|$dt|on|2"
)
mpiexec=$(command -v mpirun || true)

run_one() {    # variant-index -> prints "looptime newton cg tau_min"
  local idx=$1
  IFS='|' read -r name opts mode step newton ranks <<< "${variants[$idx]}"
  local launcher=()
  if [ "$ranks" -gt 1 ]; then
    [ -n "$mpiexec" ] || { echo "nan nan nan nan"; return; }
    launcher=("$mpiexec" --oversubscribe --allow-run-as-root -np "$ranks")
  fi
  # shellcheck disable=SC2086
  (cd "$work" && OMP_NUM_THREADS=2 "${launcher[@]}" "$LMP" $opts -in "$here/in.kokkos-bench" -log log.$idx -echo none \
      -screen none -var scene suspension -var steps "$steps" -var newton "$newton" -var dt "$step" \
      -var mode "${mode:-stable no}" >/dev/null 2>&1)
  awk '/^Loop time of/ {t = $4}
       /stable mode: [0-9]+ solves/ {for (k = 1; k <= NF; k++) {if ($k == "Newton") nw = $(k + 2); if ($k == "CG") cg = $(k + 2)}}
       /smallest pair relaxation time/ && !tau {tau = $11; sub(/;/, "", tau)}
       END {print t, (nw ? nw : "-"), (cg ? cg : "-"), tau}' "$work/log.$idx"
}

echo "kokkos-stable-bench: $(basename "$LMP"), $steps steps, minimum of $repeats runs, $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
declare -A best=() nw=() cg=()
tau=""
for ((r = 0; r < repeats; r++)); do
  for idx in "${!variants[@]}"; do
    read -r t n c ta <<< "$(run_one "$idx")"
    [ -z "$tau" ] && tau=$ta
    nw[$idx]=$n
    cg[$idx]=$c
    if [ -z "${best[$idx]:-}" ] || awk -v a="$t" -v b="${best[$idx]}" 'BEGIN {exit !(a < b)}'; then best[$idx]=$t; fi
  done
done
echo "suspension: 30000 spheres, n = 0.5, tau_min = $tau at set-up; stable runs at dt = $dt, plain at 1e-4; stable_tol 1e-6"
printf "  %-40s %12s %10s %10s %8s %8s\n" "variant" "ms / step" "vs plain" "vs stable" "Newton" "CG"
for idx in "${!variants[@]}"; do
  IFS='|' read -r name _ <<< "${variants[$idx]}"
  awk -v name="$name" -v t="${best[$idx]}" -v t0="${best[0]}" -v t1="${best[1]}" -v s="$steps" \
      -v nw="${nw[$idx]}" -v cg="${cg[$idx]}" 'BEGIN {
    printf "  %-40s %12.2f %9.2fx %9.2fx %8s %8s\n", name, t / s * 1e3, t / t0, t / t1, nw, cg }'
done
awk -v k1="${best[2]}" -v k2="${best[3]}" -v c="${best[1]}" 'BEGIN {
  printf "  kk t1 stable / cpu stable = %.2f; kk t1 / kk t2 = %.2fx speed-up\n", k1 / c, k1 / k2 }'
