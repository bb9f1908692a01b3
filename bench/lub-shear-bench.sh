#!/usr/bin/env bash
# Lubrication-dominated shear: where `stable yes` is meant to pay. A dense suspension as in the
# LAMMPS-based literature (lubrication floor smin = 1e-3 of the diameter-1 scale, St = 0.01, stiff
# elastic contacts): 216 polydisperse frictionless spheres (examples/suspension-shear, phi 0.40,
# started at rest), rate 1, density 0.04, Hooke kn 1e4 without damping, gapcut 0.25, strain
# 1 + 2, one MPI rank, for n = 0.5, 1 and 1.5. Per n:
#   stable    `stable yes` at dt = 5e-4 (5 steps per contact of the smallest pair) with
#             stable_tol 1e-6 and 1e-4, and at dt = 1e-3 (2.5 steps) with stable_tol 1e-6, 1e-4
#             and 1e-3
#   plain     the plain mode at 0.5x the smallest tau_min the first stable run sampled (every 50
#             steps)
#   reference the plain mode at 0.2x that tau_min (the converged stress)
# Prints the wall time of the time stepping (the runs' LAMMPS Loop times: wall time per simulated
# strain, without the process's start, about 0.4 s here, the same for every run, mostly MPI_Init
# waiting; the CSV keeps the process's wall time as process_s), the mean shear stress over the last strain 2 with the standard error of its
# 8 block means, the stress differences to the reference, the wall ratio plain / stable, CG
# iterations per solve and the largest overlap; writes doc/lub-shear-bench.{csv,png} (stress
# error against wall time). Prints figures; not a timed test. Issue 21's goals are printed last.
#   bash bench/lub-shear-bench.sh [LMP] [ns]     (defaults: build/lmp, "0.5 1 1.5")
# PLOT_ONLY=1 redraws the plot from doc/lub-shear-bench.csv. STRAIN="0.1 0.2" shortens the run (pre-shear and averaged strain) to try the script; NP=2 runs
# every case on 2 MPI ranks, LMP_ARGS="-k on t 2 -sf kk" with the kk styles on 2 threads,
# NEWTON=off with newton off (no reverse exchanges: each CG iteration of the solve then sends
# one ghost exchange, not two).
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
lmp=$(readlink -f "${1:-build/lmp}")
ns=${2:-"0.5 1 1.5"}
read -r strain_pre strain_avg <<< "${STRAIN:-1 2}"
deck=$root/examples/suspension-shear
work=$root/build/lub-shear-bench
mkdir -p "$work" && cd "$work"
export LAMMPS_POTENTIALS=$root/potentials OMP_NUM_THREADS=1
csv=$root/doc/lub-shear-bench.csv
launch=()
np=${NP:-1}
if [ "$np" != 1 ]; then
  launch=(mpirun --oversubscribe --allow-run-as-root -np "$np")
  csv=$root/build/lub-shear-bench/lub-shear-bench.np$np.csv
fi
[ -z "${LMP_ARGS:-}" ] || csv=$root/build/lub-shear-bench/lub-shear-bench.args.csv
newton=${NEWTON:-on}
[ "$newton" = on ] || csv=$root/build/lub-shear-bench/$(basename "${csv%.csv}").newton-$newton.csv
# the plot of doc/lub-shear-bench.csv: stress error against wall time (doc runs only)
plot() {
  # per n: run, wall, |stress error|, reference error bar, point type (one per kind of run:
  # plain, and each stable dt:tol, in the order of the CSV); runs.dat: the kinds' legend
  awk -F, 'NR > 1 { d = $8 + 0; d = (d < 0 ? -d : d); if (d < 1e-7) d = 1e-7
  run = $2 == "stable" ? "stable:" $3 ":" $12 : $2
  if (!(run in pt) && run != "reference") { pt[run] = run == "plain" ? 7 : 4 + 2 * kinds++; print pt[run], run > "runs.dat" }
  print $1, run, $5, d, $7 / $6, (run in pt ? pt[run] : 2) > ("err_" $1 ".dat") }' "$csv"
  [ "$csv" = "$root/doc/lub-shear-bench.csv" ] && command -v gnuplot > /dev/null || return 0
  local legend
  legend=$(awk '{ printf ", NaN w p pt %s ps 1.3 lc rgb \"black\" t \"%s\"", $1, $2 }' runs.dat)
  gnuplot <<GP
set terminal pngcairo size 960,560 noenhanced
set output "$root/doc/lub-shear-bench.png"
set logscale xy
set format y "%g"
set grid
set xlabel "wall time [s], one rank"
set ylabel "|stress - reference| / reference (floor 1e-7)"
set title "lubrication-dominated shear, 216 spheres: plain (0.5 tau_min), stable yes (stable:dt:tol)"
set key outside right top spacing 1.2
ns = "$ns"
plot for [i = 1:words(ns)] sprintf("err_%s.dat", word(ns, i)) u 3:(strcol(2) eq "reference" ? 1/0 : \$4):6 w p pt variable ps 1.3 lc i notitle, \
     for [i = 1:words(ns)] sprintf("err_%s.dat", word(ns, i)) u 3:(strcol(2) eq "reference" ? \$5 : 1/0) w p pt 2 ps 1.3 lc i notitle, \
     for [i = 1:words(ns)] NaN w l lw 4 lc i t sprintf("n = %s", word(ns, i)), \
     NaN w p pt 2 ps 1.3 lc rgb "black" t "reference error bar"$legend
GP
}
if [ "${PLOT_ONLY:-0}" = 1 ]; then plot; exit 0; fi
rm -f log.*    # this run's logs only (the dangerous-build count below)
"$lmp" -in "$deck/in.shear-pack" -log none -screen none -var cells 6 -var phi 0.40 -var out pack.data

# smin, vreg (as a fraction of rate x diameter) per n: for n = 1.5 smin 1e-3 puts tau_min near
# 3e-7, where the plain mode is out of reach; its row uses smin 1e-2
settings() { case $1 in 0.5) echo "0.001 0.001";; 1) echo "0.001 0.1";; 1.5) echo "0.01 0.1";; esac; }

# the stable runs: dt and stable_tol
stable_runs=("5e-4 1e-6" "5e-4 1e-4" "1e-3 1e-6" "1e-3 1e-4" "1e-3 1e-3")

run() {    # tag n dt stable tol -> prints "wall stress stderr tau_min_min cg overlap unconverged process"
  local tag=$1 n=$2 dt=$3 stable=$4 tol=${5:-1e-6} smin vreg t0 wall process
  read -r smin vreg <<< "$(settings "$n")"
  [ -z "${smin_override:-}" ] || smin=$smin_override
  # the neighbour skin: the stable mode's steps move the spheres (and the sheared box's corners)
  # 100-300x further than the plain mode's, so that a skin of 0.15 is rebuilt every 6 steps there;
  # 0.35 takes 6% off its wall time and would cost the plain mode 9% (longer lists)
  local skin=0.15
  [ "$stable" = no ] || skin=0.35
  t0=$(date +%s.%N)
  # shellcheck disable=SC2086
  "${launch[@]}" "$lmp" ${LMP_ARGS:-} -in "$deck/in.suspension-shear" -log log.$tag -screen none -echo none -var data pack.data \
    -var n "$n" -var rate 1 -var rho 0.04 -var smin "$smin" -var vreg_strain "$vreg" -var dt_strain "$dt" \
    -var stable "$stable" -var stable_tol "$tol" -var skin $skin -var newton "$newton" -var strain_pre $strain_pre -var strain_avg $strain_avg -var blocks 8 \
    -var thermo_every 50 -var dumps 16 -var tag "$tag" > /dev/null
  process=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  wall=$(awk '/^Loop time of/ { s += $4 } END { printf "%.2f", s }' log.$tag)
  local stress err taumin cg ov unconv
  stress=$(awk '/^RESULT/ { print $9 }' log.$tag)
  err=$(grep -v '^#' $tag.blocks | awk '{ v[++k] = $2; m += $2 } END { m /= k; for (i = 1; i <= k; i++) q += (v[i] - m)^2
    printf "%.3g", sqrt(q / (k - 1) / k) }')
  # thermo rows: step sxy phi tau_min
  taumin=$(awk '/^ *Step / { on = 1; next } /^Loop time/ { on = 0 } on && NF == 4 && $4 + 0 > 0 { if (m == "" || $4 < m) m = $4 } END { print m }' log.$tag)
  cg=$(grep -o "CG iterations [0-9.e+-]* per solve" log.$tag | awk '{ s += $3; k++ } END { printf "%.0f", k ? s / k : 0 }')
  unconv=$(grep -o "[0-9]* not converged" log.$tag | awk '{ s += $1 } END { print s + 0 }')
  ov=$(awk -f "$deck/overlap.awk" $tag.snap.dump | awk '{ print $1 }')
  echo "$wall $stress $err $taumin $cg $ov $unconv $process"
}

echo "n,run,dt,dt_over_tau_min,wall_s,stress,stderr,rel_diff_to_reference,cg_per_solve,overlap,unconverged,stable_tol,process_s" > "$csv"
summary=()
for n in $ns; do
  stable_rows=()
  tau=
  for k in "${!stable_runs[@]}"; do
    read -r dt_s tol_s <<< "${stable_runs[$k]}"
    read -r w_s s_s e_s tau_s cg_s ov_s un_s pr_s <<< "$(run stable.$n.$k "$n" "$dt_s" yes "$tol_s")"
    [ -n "$tau" ] || tau=$tau_s    # the plain runs' dt: from the first stable run
    stable_rows+=("stable $dt_s $w_s $s_s $e_s $cg_s $ov_s $un_s $tol_s $pr_s")
  done
  dt_p=$(awk -v t="$tau" 'BEGIN { printf "%.4g", 0.5 * t }')
  dt_r=$(awk -v t="$tau" 'BEGIN { printf "%.4g", 0.2 * t }')
  read -r w_p s_p e_p _ _ ov_p _ pr_p <<< "$(run plain.$n "$n" "$dt_p" no)"
  read -r w_r s_r e_r _ _ ov_r _ pr_r <<< "$(run reference.$n "$n" "$dt_r" no)"
  diff() { awk -v a="$1" -v b="$s_r" 'BEGIN { printf "%+.2f%%", 100 * (a - b) / b }'; }
  reldiff() { awk -v a="$1" -v b="$s_r" 'BEGIN { printf "%.3e", (a - b) / b }'; }
  for row in "${stable_rows[@]}" "plain $dt_p $w_p $s_p $e_p - $ov_p 0 - $pr_p" \
             "reference $dt_r $w_r $s_r $e_r - $ov_r 0 - $pr_r"; do
    set -- $row
    echo "$n,$1,$2,$(awk -v d="$2" -v t="$tau" 'BEGIN { printf "%.3g", d / t }'),$3,$4,$5,$(reldiff "$4"),$6,$7,$8,$9,${10}" >> "$csv"
  done
  refbar="+-$(awk -v e="$e_r" -v s="$s_r" 'BEGIN { printf "%.2f%%", 100 * e / s }')"
  summary+=("$(printf "  %-4s %-9.3g %-22s %8s %8s %7s %6s %7s  %-18s %-8s %5s %8s" "$n" "$tau" "plain (0.5 tau_min)" \
    "-" "$w_p" "-" "1x" "-" "$(printf "%.4g" "$s_p") ($(diff "$s_p"))" "$refbar" "-" "$(awk -v a="$ov_p" 'BEGIN { printf "%.2f%%", 100 * a }')")")
  for row in "${stable_rows[@]}"; do
    set -- $row
    summary+=("$(printf "  %-4s %-9.3g %-22s %8s %8s %7s %6s %7s  %-18s %-8s %5s %8s" "$n" "$tau" \
      "stable $2 ($(awk -v d="$2" -v t="$tau" 'BEGIN { printf "%.0f", d / t }') tau_min)" "$9" "$3" \
      "$(awk -v a="$w_p" -v b="$3" 'BEGIN { printf "%.1fx", a / b }')" \
      "$(awk -v d="$2" -v dp="$dt_p" -v a="$w_p" -v b="$3" 'BEGIN { printf "%.1fx", d / dp * b / a }')" "$8" \
      "$(printf "%.4g" "$4") ($(diff "$4"))" "$refbar" "$6" "$(awk -v a="$7" 'BEGIN { printf "%.2f%%", 100 * a }')")")
  done
done

# n = 1.5 with smin 1e-3, where tau_min falls near 3e-7 and the plain mode is out of reach: the
# stable mode alone at dt = 5e-4 (5 steps per contact)
stiff=""
if [[ " $ns " == *" 1.5 "* ]]; then
  read -r w_x _ _ tau_x cg_x _ un_x _ <<< "$(smin_override=0.001 run stiff.1.5 1.5 5e-4 yes 1e-4)"
  stiff="  n = 1.5, smin 0.001 (plain out of reach: tau_min $(awk -v t="$tau_x" 'BEGIN { printf "%.2g, dt = %.0f tau_min", t, 5e-4 / t }')): stable 5e-4, tol 1e-4: $w_x s, CG $cg_x per solve, $un_x unconverged"
fi

echo "lub-shear-bench: $(basename "$lmp"), 216 spheres, phi 0.40, rate 1, St 0.01, strain $strain_pre + $strain_avg, $np MPI rank(s)${LMP_ARGS:+ with $LMP_ARGS}, newton $newton, $(nproc --all) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf "  %-4s %-9s %-22s %8s %8s %7s %6s %7s  %-18s %-8s %5s %8s\n" n tau_min "run (dt)" "tol" "wall [s]" "ratio" "step" "unconv" \
  "stress (diff)" "ref err" "CG" "overlap"
printf "%s\n" "${summary[@]}"
echo "  (wall: the runs' Loop times, the process's start left out;"
echo "   stress: mean sigma_xy over strain $strain_avg and its difference to the reference at 0.2 tau_min;"
echo "   ref err: standard error of the reference's 8 block means; ratio: plain wall / stable wall;"
echo "   step: the wall time of a step against a plain step's;"
echo "   unconv: solves not converged; CG: iterations per solve; overlap: the largest, of the diameter)"
# per n, the stable run of the largest ratio whose stress is within 1% of the reference, and the
# one within the reference's error bar
awk -F, 'NR > 1 && $2 == "plain" { wp[$1] = $5 } NR > 1 && $2 == "reference" { bar[$1] = $7 / $6 }
  NR > 1 && $2 == "stable" { d = $8 < 0 ? -$8 : $8; r[NR] = $1 " " $3 " " $12 " " $5 " " d }
  END { for (k in r) { split(r[k], a, " "); n = a[1]; ratio = wp[n] / a[4]
      if (a[5] <= 0.01 && ratio > best1[n]) { best1[n] = ratio; at1[n] = a[2] " tol " a[3] }
      if (a[5] <= (bar[n] > 0.01 ? bar[n] : 0.01) && ratio > bestb[n]) { bestb[n] = ratio; atb[n] = a[2] " tol " a[3] } }
    for (n in wp) printf "  n = %s: best ratio within 1%%: %s; within the error bar (+-%.1f%%): %s\n", n,
      best1[n] ? sprintf("%.1fx (dt %s)", best1[n], at1[n]) : "none", 100 * bar[n],
      bestb[n] ? sprintf("%.1fx (dt %s)", bestb[n], atb[n]) : "none" }' "$csv" | sort
# what the tolerance moves: each looser stable_tol against 1e-6 at the same dt
awk -F, 'NR > 1 && $2 == "stable" { st[$1 " " $3 " " $12] = $6 }
  END { for (k in st) { split(k, a, " "); if (a[3] == "1e-6" || !((a[1] " " a[2] " 1e-6") in st)) continue
      b = st[a[1] " " a[2] " 1e-6"]; d = (st[k] - b) / b
      printf "  n = %s, dt %s: stable_tol %s moves the mean stress by %.1e of its value against 1e-6\n", a[1], a[2], a[3], d } }' "$csv" | sort
# a step against a plain one, per n, at 50 to 100 tau_min (the goal's range), per tolerance
awk -F, 'NR > 1 && $2 == "plain" { wp[$1] = $5; dp[$1] = $3 }
  NR > 1 && $2 == "stable" && $4 >= 50 && $4 <= 100 { row[NR] = $1 " " $3 " " $4 " " $12 " " $5 }
  END { for (k in row) { split(row[k], a, " ")
      printf "  n = %s, dt %s (%.0f tau_min), stable_tol %s: a step costs %.1fx a plain one\n", a[1], a[2], a[3], a[4],
        a[2] / dp[a[1]] * a[5] / wp[a[1]] } }' "$csv" | sort
[ -z "$stiff" ] || echo "$stiff"
echo "  goals (issue 21): ratio >= 10x for every n with the stable stress within 1% (or the error"
echo "  bar); CG < 100 per solve (also for n = 1.5 with smin 0.001); a step at 50-100 tau_min at"
echo "  most 10x a plain step; no solve unconverged ($(awk -F, '$2 == "stable" { s += $11 } END { print s + 0 }' "$csv") here)"
# a neighbour build that came late (spheres moved past half the skin) could miss pairs
echo "  dangerous neighbour builds over all runs: $(cat log.* | awk '/^Dangerous builds/ { s += $4 } END { print s + 0 }')"

plot
echo "wrote $csv$([ "$csv" != "$root/doc/lub-shear-bench.csv" ] || echo " and doc/lub-shear-bench.png")"
