#!/bin/bash
# Suspension (phi ~ 0.4) in power-law fluids n = 0.5, 1, 1.5 under simple shear at three rates:
# relative viscosity 1 + sigma_xy(particles) / (K rate^n) against rate, and the log-log slope of
# the particle shear stress, which follows the fluid's n (shear thinning/thickening).
# Prints the table and slopes, plots suspension-shear.png.   bash run.sh path/to/lmp
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
LMP=$(readlink -f "${1:?usage: run.sh LMP}")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${WORK:-$root/build/examples/suspension-shear}
mkdir -p "$work" && cd "$work"
export LAMMPS_POTENTIALS=${LAMMPS_POTENTIALS:-$root/potentials}
: > results.dat
for n in 0.5 1 1.5; do
  for rate in 0.03 0.1 0.3; do
    "$LMP" -in "$here/in.suspension-shear" -log none -var n $n -var rate $rate -var steps ${STEPS:-4000} \
      -echo none > run.$n.$rate.txt
    grep RESULT run.$n.$rate.txt | awk '{print $3, $5, $7, $9, $11}' >> results.dat
  done
done
echo "suspension-shear: n  rate  phi  sigma_xy  relative viscosity"
cat results.dat
awk '{ if ($1 != cur) { if (cur != "") print_slope(); cur = $1; k = 0 } x[k] = log($2); y[k] = log($4); k++ }
     function print_slope() { printf "suspension-shear: n = %s: d ln(sigma_xy) / d ln(rate) = %.3f (fluid: %s)\n", cur, (y[k-1]-y[0])/(x[k-1]-x[0]), cur }
     END { print_slope() }' results.dat
if command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal pngcairo size 800,560 noenhanced
set output "$work/suspension-shear.png"
set logscale xy
set xlabel "shear rate (LJ units)"
set ylabel "relative viscosity 1 + sigma_xy / (K rate^n)"
set title "polydisperse suspension, phi ~ 0.4, squeeze/powerlaw + granular"
plot for [n in "0.5 1 1.5"] "results.dat" u 2:((abs(\$1-(n+0)) < 1e-9) ? \$5 : 1/0) w lp pt 7 t "n = ".n
GP
  echo "suspension-shear: plot written to $work/suspension-shear.png (copy it to examples/suspension-shear/ to update the committed one)"
fi
