#!/bin/bash
# Two spheres approaching in a power-law fluid: LAMMPS (pair squeeze/powerlaw, default OCTAVE
# form) against the formula with the core's reference f(n, c), over a sweep of gaps, for several n,
# and the Newtonian limit. Prints what it checks; exits non-zero on failure; plots two-spheres.png.
#   bash examples/two-spheres/run.sh path/to/lmp
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
LMP=$(readlink -f "${1:?usage: run.sh LMP}")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${WORK:-$root/build/examples/two-spheres}
mkdir -p "$work"
cd "$work"
export LAMMPS_POTENTIALS=${LAMMPS_POTENTIALS:-$root/potentials}

${CXX:-g++} -O2 -std=c++17 -I"$root/src" -o check_forces "$here/check_forces.cpp"
echo "two-spheres: LAMMPS squeeze/powerlaw force vs eq. (1) with the reference f(n, c)"
status=0
for n in 0.3 0.5 1 1.5 2; do
  "$LMP" -in "$here/in.two-spheres" -log none -screen none -var n $n -var out forces.n$n.dump
  ./check_forces forces.n$n.dump $n 1.0 1e-10 table.n$n.dat || status=1
done
if command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,600 noenhanced
set output "$work/two-spheres.png"
set logscale xy
set format y "%.0e"
set xlabel "surface gap s0 / R"
set ylabel "F / (K V^n R^(2-n))"
set key top right
set title "two spheres, R1 = 1, R2 = 0.5..2: LAMMPS (points) vs formula (lines); dashed: Reynolds, n = 1"
plot for [n in "0.3 0.5 1 1.5 2"] "table.n".n.".dat" u 1:6 w p pt 7 ps 0.8 t "LAMMPS n = ".n, \
     for [n in "0.3 0.5 1 1.5 2"] "table.n".n.".dat" u 1:7 w l lc rgb "gray" notitle, \
     "table.n1.dat" u 1:8 w l dt 2 lw 2 t "Reynolds (3/2) pi mu R^2 V / s0"
GP
  echo "two-spheres: plot written to $work/two-spheres.png (copy it to examples/two-spheres/ to update the committed one)"
fi
[ $status -eq 0 ] && echo "two-spheres: all checks passed" || echo "two-spheres: CHECKS FAILED"
exit $status
