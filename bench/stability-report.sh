#!/usr/bin/env bash
# Trajectory error of two loaded spheres against dt/tau and against wall time, for the plain and
# the stable mode and the forms OCTAVE, A5 and exact: doc/stability-report.{csv,png}.
# usage: bash bench/stability-report.sh [build-dir] [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
quick=${2:-}
csv=doc/stability-report.csv
LAMMPS_POTENTIALS=$PWD/potentials "$build/squeeze-stability-report" $quick | tee "$csv"
plot() {  # plot N: one panel per n
  local n=$1
  for mode in plain stable; do for form in OCTAVE A5 exact; do
    awk -F, -v n="$n" -v m="$mode" -v f="$form" 'NR>1 && $1==n && $2==m && $3==f {e=$6; if (e=="inf" || e>1e3) e=1e3; print $4, e, $7}' "$csv" > "build/stab_${n}_${mode}_${form}.dat"
  done; done
}
for n in 0.50 1.00 1.50; do plot $n; done
gnuplot <<GP
set terminal pngcairo size 1500,900 font ",11"
set output 'doc/stability-report.png'
set multiplot layout 2,3 title "Two spheres under a load: trajectory error (capped at 1e3 = blown up) for plain and stable mode"
set logscale xy
set grid
set format y "10^{%L}"
set key bottom right font ",9"
do for [n in "0.50 1.00 1.50"] {
  set title sprintf("n = %s: error against dt/tau", n)
  set xlabel "dt / tau"
  set ylabel "max relative gap error"
  plot for [m in "plain stable"] for [f in "OCTAVE A5 exact"] sprintf("build/stab_%s_%s_%s.dat", n, m, f) u 1:2 w lp title sprintf("%s %s", m, f)
}
do for [n in "0.50 1.00 1.50"] {
  set title sprintf("n = %s: error against wall time", n)
  set xlabel "LAMMPS wall time [s]"
  set ylabel "max relative gap error"
  plot for [m in "plain stable"] for [f in "OCTAVE A5 exact"] sprintf("build/stab_%s_%s_%s.dat", n, m, f) u 3:2 w lp title sprintf("%s %s", m, f)
}
unset multiplot
GP
echo "wrote $csv and doc/stability-report.png"
