#!/bin/bash
# Pair time per neighbour pair per step: squeeze/powerlaw (CPU) against squeeze/powerlaw/kk with
# 1 and 2 threads and the Kokkos choices that decide threaded performance, on two scenes
# (bench/in.kokkos-bench): the lattice scene of bench/in.pair-bench (every pair inside gapcut)
# and a 30,000-sphere polydisperse suspension. Prints figures; not a timed test.
#   bash bench/kokkos-bench.sh [LMP] [repeats] [steps]     (defaults: build/lmp 5 200)
# Every variant runs `repeats` times, interleaved with the others; the minimum pair time counts
# (the machine may be shared). Pairs: the half-list pair count of the CPU run (a full list holds
# each pair twice; the time is still divided by the physical pairs).
# Goals (issue 5): kk 1 thread within 1.1x of the CPU style; 2 threads >= 1.8x faster than 1.
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
LMP=$(readlink -f "${1:-$root/build/lmp}")
repeats=${2:-5}
steps=${3:-200}
export LAMMPS_POTENTIALS=${LAMMPS_POTENTIALS:-$root/potentials}
export OMP_PROC_BIND=${OMP_PROC_BIND:-false}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# name | command-line options | pair_style | newton
variants=(
  "cpu|||on"
  "kk t1 half newton on|-k on t 1 -sf kk||on"
  "kk t1 half newton off|-k on t 1 -sf kk -pk kokkos newton off||off"
  "kk t1 full|-k on t 1 -sf kk -pk kokkos neigh full newton off||off"
  "kk t2 half/thread newton on (duplicated)|-k on t 2 -sf kk||on"
  "kk t2 half/thread newton off (duplicated)|-k on t 2 -sf kk -pk kokkos newton off||off"
  "kk t2 full|-k on t 2 -sf kk -pk kokkos neigh full newton off||off"
  "cpu, 2 MPI ranks|||on"
)
mpiexec=$(command -v mpirun || true)

run_one() {    # scene variant-index -> prints "pairtime neighbours"
  local scene=$1 idx=$2
  IFS='|' read -r name opts extra newton <<< "${variants[$idx]}"
  local launcher=()
  if [[ $name == *"MPI ranks"* ]]; then
    [ -n "$mpiexec" ] || { echo "nan 0"; return; }
    launcher=("$mpiexec" --oversubscribe --allow-run-as-root -np 2)
  fi
  # shellcheck disable=SC2086
  (cd "$work" && OMP_NUM_THREADS=1 "${launcher[@]}" "$LMP" $opts -in "$here/in.kokkos-bench" -log none -echo none \
      -var scene "$scene" -var steps "$steps" -var newton "$newton" -var style "squeeze/powerlaw$extra") |
    awk '/^Pair +\|/ {t = $5} /^Total # of neighbors/ {n = $NF} END {print t, n}'
}

echo "kokkos-bench: $(basename "$LMP"), $steps steps, minimum of $repeats runs, $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
for scene in lattice suspension; do
  declare -A best=()
  pairs=0
  for ((r = 0; r < repeats; r++)); do
    for idx in "${!variants[@]}"; do
      read -r t n <<< "$(run_one "$scene" "$idx")"
      if [ "$idx" -eq 0 ]; then pairs=$n; fi
      if [ -z "${best[$idx]:-}" ] || awk -v a="$t" -v b="${best[$idx]}" 'BEGIN {exit !(a < b)}'; then best[$idx]=$t; fi
    done
  done
  echo
  echo "scene $scene: $pairs neighbour pairs (half list), $steps steps"
  printf "  %-44s %10s %14s %10s\n" "variant" "pair time" "ns/pair/step" "vs cpu"
  for idx in "${!variants[@]}"; do
    IFS='|' read -r name _ <<< "${variants[$idx]}"
    awk -v name="$name" -v t="${best[$idx]}" -v t0="${best[0]}" -v n="$pairs" -v s="$steps" 'BEGIN {
      printf "  %-44s %9.4fs %14.2f %9.2fx\n", name, t, t / (n * s) * 1e9, t / t0 }'
  done
  awk -v c="${best[0]}" -v k1="${best[1]}" -v k2="${best[4]}" 'BEGIN {
    printf "  goals: kk t1 / cpu = %.2f (goal <= 1.1); kk t1 / kk t2 = %.2fx speed-up (goal >= 1.8)\n", k1 / c, k1 / k2 }'
  unset best
done
