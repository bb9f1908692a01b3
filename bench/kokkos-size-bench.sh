#!/usr/bin/env bash
# At which size does squeeze/powerlaw/kk overtake the CPU style? The sheared hybrid deck of
# examples/suspension-shear (pair granular + squeeze/powerlaw overlaid, n = 1, phi 0.40, rate 1,
# St 0.01, smin 1e-3) at cells^3 spheres, plain (dt = 4e-6, 0.5 tau_min, 2000 steps) and
# `stable yes` (dt = 5e-4, 320 steps), CPU style against kk with 1 and 2 threads (stable_serial
# auto), and in stable mode also kk on 2 threads with the solve as kernels (stable_serial no),
# one MPI rank. Prints the loop time per step of each (fastest of `repeats` interleaved runs)
# and kk's speed-up over the CPU style. Prints figures; not a timed test.
#   bash bench/kokkos-size-bench.sh [LMP] [cells...]     (defaults: build/lmp 6 10 16 20 24)
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
lmp=$(readlink -f "${1:-build/lmp}")
shift || true
sizes=${*:-"6 10 16 20 24"}
repeats=${REPEATS:-2}
deck=$root/examples/suspension-shear
work=$root/build/kokkos-size-bench
mkdir -p "$work" && cd "$work"
export LAMMPS_POTENTIALS=$root/potentials OMP_NUM_THREADS=1 OMP_PROC_BIND=${OMP_PROC_BIND:-false}
modes=("" "-k on t 1 -sf kk" "-k on t 2 -sf kk" "-k on t 2 -sf kk -var stable_serial no")

run() {    # cells mode-index stable -> ms per step
  local cells=$1 m=$2 stable=$3 dt=4e-6 strain=0.004 log
  [ "$stable" = yes ] && dt=5e-4 strain=0.08
  log=log.$cells.$m.$stable
  # shellcheck disable=SC2086
  "$lmp" ${modes[$m]} -in "$deck/in.suspension-shear" -log "$log" -screen none -echo none \
    -var data pack.$cells.data -var n 1 -var rate 1 -var rho 0.04 -var smin 0.001 -var vreg_strain 0.1 \
    -var dt_strain $dt -var stable $stable -var stable_tol 1e-6 -var strain_pre $strain -var strain_avg $strain \
    -var blocks 2 -var dumps 0 -var tag size > /dev/null
  awk '/^Loop time of/ { t += $4; s += $9 } END { printf "%.4f", 1000 * t / s }' "$log"
}

echo "kokkos-size-bench: $(basename "$lmp"), hybrid granular + squeeze/powerlaw, n = 1, one rank, fastest of $repeats runs, $(nproc --all) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf "  %-8s %-7s %10s %10s %10s %9s %9s %12s\n" spheres mode "CPU ms" "kk t1 ms" "kk t2 ms" "t1 gain" \
  "t2 gain" "t2 kernels"
for cells in $sizes; do
  [ -f pack.$cells.data ] ||
    "$lmp" -in "$deck/in.shear-pack" -log none -screen none -var cells "$cells" -var phi 0.40 -var out pack.$cells.data
  for stable in no yes; do
    declare -A best=()
    used="0 1 2"
    [ $stable = yes ] && used="0 1 2 3"
    for ((r = 0; r < repeats; r++)); do
      for m in $used; do
        t=$(run "$cells" $m $stable)
        if [ -z "${best[$m]:-}" ] || awk -v a="$t" -v b="${best[$m]}" 'BEGIN { exit !(a < b) }'; then best[$m]=$t; fi
      done
    done
    printf "  %-8s %-7s %10s %10s %10s %8.2fx %8.2fx %12s\n" $((cells * cells * cells)) \
      "$([ $stable = yes ] && echo stable || echo plain)" "${best[0]}" "${best[1]}" "${best[2]}" \
      "$(awk -v a="${best[0]}" -v b="${best[1]}" 'BEGIN { print a / b }')" \
      "$(awk -v a="${best[0]}" -v b="${best[2]}" 'BEGIN { print a / b }')" "${best[3]:--}"
    unset best
  done
done
echo "  (ms per step of the whole run: loop time / steps; gain: CPU time / kk time, > 1: kk faster;"
echo "   kk runs take stable_serial auto; t2 kernels: kk t2 with stable_serial no, the solve as kernels)"
