#!/bin/bash
# Pair time per neighbour pair per step: squeeze/powerlaw (n = 0.5, default OCTAVE form) against
# gran/hooke in contact, on one lattice scene with the same pair count, in one LAMMPS run.
#   bash bench/pair-bench.sh [LMP] [cells] [steps]     (defaults: build/lmp 20 300; 1 MPI rank)
# Goal (issue 3): squeeze/powerlaw <= 0.8x gran/hooke.
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
LMP=$(readlink -f "${1:-$root/build/lmp}")
cells=${2:-20}
steps=${3:-300}
export LAMMPS_POTENTIALS=${LAMMPS_POTENTIALS:-$root/potentials}
export OMP_NUM_THREADS=1
log=$(mktemp)
trap 'rm -f "$log"' EXIT
(cd "$(dirname "$log")" && "$LMP" -in "$here/in.pair-bench" -log none -var cells "$cells" -var steps "$steps" > "$log")
# per run: "Pair    | min | avg | max | ..." and "Total # of neighbors = N"
mapfile -t pair_t < <(awk '/^Pair +\|/ {print $5}' "$log")
mapfile -t neigh < <(awk '/^Total # of neighbors/ {print $NF}' "$log")
if [ ${#pair_t[@]} -ne 2 ] || [ ${#neigh[@]} -ne 2 ]; then
  echo "pair-bench: could not read the timings from the LAMMPS output" >&2
  cat "$log" >&2
  exit 1
fi
awk -v ts="${pair_t[0]}" -v ns="${neigh[0]}" -v tg="${pair_t[1]}" -v ng="${neigh[1]}" -v steps="$steps" -v cells="$cells" 'BEGIN {
  sq = ts / (ns * steps) * 1e9; gr = tg / (ng * steps) * 1e9
  printf "pair-bench: %d^3 simple-cubic lattice, %d steps, 1 MPI rank, 1 thread\n", cells, steps
  printf "  squeeze/powerlaw n=0.5 (OCTAVE): %8d pairs, pair time %.3f s, %6.2f ns per pair per step\n", ns, ts, sq
  printf "  gran/hooke (all in contact):     %8d pairs, pair time %.3f s, %6.2f ns per pair per step\n", ng, tg, gr
  printf "  ratio squeeze/powerlaw : gran/hooke = %.2f (goal <= 0.8)\n", sq / gr
}'
