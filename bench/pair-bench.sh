#!/bin/bash
# Pair time per neighbour pair per step on one lattice scene (bench/in.pair-bench), where every
# style computes the same pairs: squeeze/powerlaw for n = 0.35, 0.5, 1 and 1.5 (default form;
# 0.35 takes the general x^n) against gran/hooke in contact and lubricate, and lj/cut as the
# machine's reference for what Kokkos threads give; CPU style and kk with 1 and 2 threads. The
# "dilute" rows are another scene (about half the listed pairs inside gapcut): per listed pair.
#   bash bench/pair-bench.sh [LMP] [cells] [steps] [repeats]   (defaults: build/lmp 24 300 3)
# Every run is repeated `repeats` times, interleaved with the others; the median counts.
# Goals (issue 22): squeeze/powerlaw <= 0.6x gran/hooke per pair for every n; kk 2 threads
# >= 1.8x faster than 1. Prints figures; not a timed test.
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
LMP=$(readlink -f "${1:-$root/build/lmp}")
cells=${2:-24}
steps=${3:-300}
repeats=${4:-3}
export LAMMPS_POTENTIALS=${LAMMPS_POTENTIALS:-$root/potentials}
export OMP_PROC_BIND=${OMP_PROC_BIND:-false}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# label | in.pair-bench variables
styles=(
  "squeeze/powerlaw n=0.35|-var style squeeze -var n 0.35"
  "squeeze/powerlaw n=0.5|-var style squeeze -var n 0.5"
  "squeeze/powerlaw n=1|-var style squeeze -var n 1"
  "squeeze/powerlaw n=1.5|-var style squeeze -var n 1.5"
  "gran/hooke (in contact)|-var style hooke"
  "lubricate (squeeze term)|-var style lubricate"
  "lj/cut|-var style lj"
  "dilute: squeeze n=0.35|-var style squeeze -var scene dilute -var n 0.35"
  "dilute: squeeze n=0.5|-var style squeeze -var scene dilute -var n 0.5"
)
modes=("" "-k on t 1 -sf kk" "-k on t 2 -sf kk")
kokkos=0
case "$("$LMP" -h)" in *"KOKKOS package API"*) kokkos=1 ;; esac
[ "$kokkos" = 1 ] || modes=("")

run_one() {    # style-index mode-index -> "pairtime neighbours kk(0/1)"
  local vars opts
  IFS='|' read -r _ vars <<< "${styles[$1]}"
  opts=${modes[$2]}
  # shellcheck disable=SC2086
  (cd "$work" && OMP_NUM_THREADS=1 "$LMP" $opts -in "$here/in.pair-bench" -log none -echo none \
      -var cells "$cells" -var steps "$steps" $vars) |
    awk '/^Pair +\|/ {t = $5} /^Total # of neighbors/ {n = $NF}
         /^  \([0-9]+\) pair / {kk = ($3 ~ /\/kk,?$/)} END {print t, n, kk + 0}'
}

declare -A times=() pairs=() is_kk=()
for ((r = 0; r < repeats; r++)); do
  for s in "${!styles[@]}"; do
    for m in "${!modes[@]}"; do
      read -r t n k <<< "$(run_one "$s" "$m")"
      if [ -z "$t" ] || [ -z "$n" ]; then
        echo "pair-bench: no timing from the run of ${styles[$s]%%|*} ${modes[$m]}" >&2
        exit 1
      fi
      times[$s,$m]="${times[$s,$m]:-} $t"
      [ "$m" != 0 ] || pairs[$s]=$n
      is_kk[$s,$m]=$k
    done
  done
done

median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : 0.5 * (v[NR / 2] + v[NR / 2 + 1])}'; }
ns() { awk -v t="$1" -v n="$2" -v s="$steps" 'BEGIN {printf "%.1f", t / (n * s) * 1e9}'; }

echo "pair-bench: $(basename "$LMP"), ${cells}^3 simple-cubic lattice, ${pairs[0]} pairs (half list), $steps steps,"
echo "  1 MPI rank, median of $repeats interleaved runs, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
hooke=$(ns "$(echo "${times[4,0]}" | median)" "${pairs[4]}")
if [ "$kokkos" = 1 ]; then
  printf "  %-26s %9s %9s %9s %9s %7s\n" "ns per pair per step" "CPU" "vs hooke" "kk t1" "kk t2" "t1/t2"
else
  printf "  %-26s %9s %9s\n" "ns per pair per step" "CPU" "vs hooke"
fi
for s in "${!styles[@]}"; do
  label=${styles[$s]%%|*}
  cpu=$(ns "$(echo "${times[$s,0]}" | median)" "${pairs[$s]}")
  if [[ $label == dilute* ]]; then
    line=$(printf "  %-26s %9s %9s" "$label" "$cpu" "-")
  else
    line=$(printf "  %-26s %9s %8.2fx" "$label" "$cpu" "$(awk -v a="$cpu" -v b="$hooke" 'BEGIN {print a / b}')")
  fi
  if [ "$kokkos" = 1 ]; then
    if [ "${is_kk[$s,1]}" = 1 ]; then
      t1=$(ns "$(echo "${times[$s,1]}" | median)" "${pairs[$s]}")
      t2=$(ns "$(echo "${times[$s,2]}" | median)" "${pairs[$s]}")
      line+=$(printf " %9s %9s %6.2fx" "$t1" "$t2" "$(awk -v a="$t1" -v b="$t2" 'BEGIN {print a / b}')")
    else
      line+=$(printf " %9s %9s %7s" "no kk" "no kk" "-")
    fi
  fi
  echo "$line"
done
echo "  goals: squeeze/powerlaw <= 0.6x gran/hooke for every n; kk t1/t2 >= 1.8x"
