#!/bin/bash
# Spheres settling in a power-law fluid (n = 0.5, 1, 1.5, the same K), with the creeping-flow
# one-body drag F = 3 pi K d^(2-n) U^n X(n) (X(n) of a sphere in an unbounded fluid, computed by
# bench/drag-factor.py: see settle.drag), the lubrication film of squeeze/powerlaw and Hooke
# contacts (pair granular, hybrid/overlay).
# Checks, and exits non-zero if one fails:
#  (0) settle.drag's X(n) against bench/drag-factor.py and independent bounds (check_drag.sh);
#  (1) one sphere settling from rest onto a fixed sphere (in.settle-pair), gap 0.5 R1 -> 0.01 R1:
#      the LAMMPS gap history against the same model (gravity + drag with the computed X +
#      squeeze law) integrated as a 1-D ODE by RK4 in check_approach.cpp, max relative gap error
#      < 1%, per n;
#  (2) 392 polydisperse spheres (d 0.8..1.2, 7 x 7 x 8, volume fraction 0.185) settling onto a
#      floor of frozen spheres on NP ranks: the settling speed U of the spheres above z = 6 over
#      1 <= t <v_t> <= 4 within 0.9..1.05 of the mean isolated-sphere speed v_t of those same
#      spheres (the model has no back flow), and the speeds in the order the isolated speeds
#      predict: with g d^(1+n) / (18 K) = 1 at d = 1, v_t = X(n)^(-1/n) there, so X(0.5) = 1.48
#      > 1 > X(1.5) = 0.26 gives U(1.5) > U(1) > U(0.5); U / v_t is printed beside Richardson-Zaki
#      (1 - phi0)^4.65 (the Newtonian creeping-flow exponent; report only: without back flow the
#      model cannot reproduce it);
#  (3) lubrication delays contacts: the times at which the contact count first reaches
#      N = 1, 2, ..., nxy^2 (one layer) are on average at least 1.1x those of the same run with
#      the film switched off (Klub = 0, drag kept), per n; this and (1) fail with KLUB=0;
#  (4) no lost atoms, no NaN/inf, no sphere below the floor, a sediment of packing 0.55..0.72;
#  (5) 1 rank against NP ranks over 500 steps from a restart in mid-settling (contacts and
#      lubricated pairs active): thermo equal to 1e-10 relative (chaotic divergence later on is
#      expected and not checked).
# KOKKOS=1: also (6) the same 500-step reruns with -k on t 2 -sf kk (1 rank) against the CPU
# style to 1e-10, and the n = 1 settling with -sf kk against the CPU run (settling speed and
# packing to 2%); skipped with a message if this lmp has no squeeze/powerlaw/kk.
# SHORT=1 (ctest): 80 spheres (4 x 4 x 5) on a 6 x 6 floor, U above z = 3.5 over
# 0.5 <= t <v_t> <= 1.5, shorter runs; every check above runs.
# KLUB=x: the film's consistency in every run but the Klub = 0 reference of (3) (default K = 1).
# Plots suspension-settle.png. Writes only under WORK (default build/examples/suspension-settle).
#   bash run.sh path/to/lmp      (NP=2 ranks by default)
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
LMP=$(readlink -f "${1:?usage: run.sh LMP}")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${WORK:-$root/build/examples/suspension-settle}
mkdir -p "$work" && cd "$work"
export LAMMPS_POTENTIALS=${LAMMPS_POTENTIALS:-$root/potentials}
export OMP_NUM_THREADS=1
NP=${NP:-2}
MPIRUN=${MPIRUN:-mpirun --oversubscribe --allow-run-as-root}
t_start=$(date +%s.%N)
status=0
ns="0.5 1 1.5"
K=1.0 G=18.0
KLUB=${KLUB:-$K}
if [ "${SHORT:-0}" = 1 ]; then
  geom="-var nxy 4 -var nz 5 -var nfloor 6 -var zmeas 3.5"
  nxy=4 tv=8 restart_tv=3 win_lo=0.5 win_hi=1.5 zmeas=3.5 label="SHORT: 80 spheres (4 x 4 x 5) + 36-sphere floor"
else
  geom="" nxy=7 tv=14 restart_tv=5 win_lo=1 win_hi=4 zmeas=6 label="392 spheres (7 x 7 x 8) + 100-sphere floor"
fi
layer=$((nxy * nxy))

fail() { echo "suspension-settle: FAIL: $*"; status=1; }
# lmp [launcher words] -- args: runs, on error prints the log's tail
lmp_run() {
  local log=$1; shift
  if ! "$@" -log "$log" -screen none -echo none -var dir "$here"; then
    echo "suspension-settle: LAMMPS failed: $*"; tail -n 20 "$log"; exit 1
  fi
}
# thermo rows of a log (between the last 'Step' header and its 'Loop time' line)
thermo_rows() { awk '/^ *Step /{p=1; n=0; delete r; next} /^Loop time/{p=0} p{r[n++]=$0} END{for(i=0;i<n;i++) print r[i]}' "$1"; }
# largest relative difference of two thermo tables (same steps), columns 3.. (atoms: exact)
maxrel() {
  paste -d'\n' <(thermo_rows "$1") <(thermo_rows "$2") | awk '
    NR % 2 == 1 { split($0, a); next }
    { nf = split($0, b); if (a[1] != b[1] || a[2] != b[2]) { bad = 1 }
      for (i = 3; i <= nf; i++) { d = a[i] - b[i]; if (d < 0) d = -d; s = (a[i] < 0 ? -a[i] : a[i]);
        t = (b[i] < 0 ? -b[i] : b[i]); if (t > s) s = t; r = (s > 1e-300) ? d / s : 0; if (r > m) m = r } }
    END { if (bad || NR == 0) print "inf"; else printf "%.3g\n", m }'
}
# first time the contact count of a settle .dat file reaches N (linear between samples); "none"
t_contacts() {
  awk -v N=$2 '!/^#/ { if ($6 >= N) { if (k) printf "%.4g\n", t0 + ($1 - t0) * (N - c0) / ($6 - c0); else print $1; f = 1; exit }
                       t0 = $1; c0 = $6; k = 1 } END { if (!f) print "none" }' "$1"
}
# mean over N = 1..M of t_film(N) / t_dry(N), the first (sample) times at which the contact counts
# of two .dat files reach N; "none" if one of them never reaches M
delay_ratio() {
  awk -v M=$3 'FNR == 1 { f++ } /^#/ { next }
    { for (N = 1; N <= M; N++) if (!((f, N) in T) && $6 >= N) T[f, N] = $1 }
    END { for (N = 1; N <= M; N++) if (((1, N) in T) && ((2, N) in T) && T[2, N] > 0) { s += T[1, N] / T[2, N]; k++ }
          if (k == M) printf "%.3f\n", s / k; else print "none" }' "$1" "$2"
}

# (0) the drag factor of settle.drag against bench/drag-factor.py's computed values (drag.csv)
bash "$here/check_drag.sh" "$LMP" || fail "the drag factor X(n) of settle.drag"
x_computed() { awk -F, -v n=$1 'NR > 1 && $1 + 0 == n + 0 {print $2}' drag.csv; }

# (1) one sphere onto a fixed one against the 1-D ODE
${CXX:-g++} -O2 -std=c++17 -I"$root/src" -o check_approach "$here/check_approach.cpp"
echo "suspension-settle: (1) one sphere (d 1) settling from rest onto a fixed sphere (d 1.2), K = $K (film K = $KLUB),"
echo "  g = $G, gapcut 0.25, smin 1e-5, vreg 0, dt 5e-5: LAMMPS gap history against the 1-D ODE (RK4)"
for n in $ns; do
  lmp_run log.pair.n$n "$LMP" -in "$here/in.settle-pair" -var n $n -var K $K -var Klub $KLUB -var g $G \
    -var dt 5e-5 -var printevery 20 -var out approach.n$n.dat
  ./check_approach approach.n$n.dat $n $K $G 1.0 1.0 1.2 0.25 0.005 0.01 approach.n$n.table "$(x_computed $n)" ||
    fail "n = $n: LAMMPS gap history off the ODE's"
done

# (2)-(4) the suspension: NP ranks; the Klub = 0 reference only as far as its contacts need
echo "suspension-settle: $label, box side $(awk -v k=$nxy 'BEGIN{printf "%.3g", k * 10 / 7}'), K = $K (film K = $KLUB), g = $G, dt = 6e-4,"
echo "  run to t <v_t> = $tv, squeeze/powerlaw gapcut 0.25 smin 0.02 vreg 1e-3, $NP MPI ranks"
for n in $ns; do
  lmp_run log.settle.n$n $MPIRUN -np "$NP" "$LMP" -in "$here/in.suspension-settle" -var n $n $geom -var Klub $KLUB \
    -var tv $tv -var printevery 50 -var out settle.n$n.dat -var restart_tv $restart_tv -var restart_file settle.n$n.restart
  lmp_run log.dry.n$n $MPIRUN -np "$NP" "$LMP" -in "$here/in.suspension-settle" -var n $n $geom -var Klub 0 \
    -var tv 2.5 -var printevery 50 -var out dry.n$n.dat
done

echo "suspension-settle: (2) settling speed U = -<vz> of the spheres above z = $zmeas over $win_lo <= t <v_t> <= $win_hi"
echo "  (<v_t>: isolated-sphere speed over all spheres), against v_t of those same spheres (drag of settle.drag)"
echo "  and Richardson-Zaki (1 - phi0)^4.65 (report only);"
echo "  (3) t_c: time at which the contacts first reach $layer (one layer), with and without the film;"
echo "  delay: t_film(N) / t_dry(N) averaged over N = 1..$layer contacts"
printf "  %-4s %7s %8s %8s %8s %7s %7s %7s %7s %7s %6s %8s %8s\n" n 'X(n)' '<v_t>' U v_t U/v_t phi0 RZ t_c t_c,dry delay phi_end contacts
: > speeds.dat
for n in $ns; do
  log=log.settle.n$n dat=settle.n$n.dat
  read -r natoms vt X phi0 <<< "$(awk '/^INIT/{print $5, $9, $11, $13}' $log)"
  read -r atoms zcm phi zmin contacts <<< "$(awk '/^FINAL/{print $5, $9, $11, $13, $15}' $log)"
  read -r U vthi <<< "$(awk -v v=$vt -v a=$win_lo -v b=$win_hi '!/^#/ && $1 * v >= a && $1 * v <= b {s += -$4; w += $8; k++}
      END {printf "%.6g %.6g", (k ? s / k : 0), (k ? w / k : 1)}' $dat)"
  ratio=$(awk -v u=$U -v v=$vthi 'BEGIN{printf "%.4f", u / v}')
  rz=$(awk -v p=$phi0 'BEGIN{printf "%.4f", exp(4.65 * log(1 - p))}')
  tc=$(t_contacts $dat $layer) tcd=$(t_contacts dry.n$n.dat $layer)
  delay=$(delay_ratio $dat dry.n$n.dat $layer)
  printf "  %-4s %7.4f %8.4f %8.4f %8.4f %7s %7.4f %7s %7s %7s %6s %8.4f %8s\n" $n $X $vt $U $vthi $ratio $phi0 $rz $tc $tcd $delay $phi $contacts
  echo "$n $U $vt" >> speeds.dat
  awk -v r=$ratio 'BEGIN{exit !(r > 0.9 && r < 1.05)}' || fail "n = $n: U/v_t = $ratio outside 0.9..1.05"
  # (3)
  awk -v r=$delay 'BEGIN{exit !(r != "none" && r >= 1.1)}' ||
    fail "n = $n: contacts form only $delay times as late with the film as without (limit 1.1; is the film on?)"
  # (4)
  [ "$atoms" = "$natoms" ] || fail "n = $n: $atoms atoms at the end ($natoms created): lost atoms"
  if thermo_rows $log | awk -v N=$natoms '$2 != N {exit 1}' && ! grep -qiE 'nan|inf' <(thermo_rows $log) $dat; then :
  else fail "n = $n: NaN/inf or lost atoms in the thermo output"; fi
  grep -q "WARNING: Lost atoms" $log && fail "n = $n: lost atoms"
  awk -v z=$zmin -v p=$phi 'BEGIN{exit !(z > 0.4 && p > 0.55 && p < 0.72)}' ||
    fail "n = $n: zmin = $zmin (must be > 0.4: none through the floor), packing $phi (0.55..0.72)"
done
awk '{U[NR] = $2; V[NR] = $3} END {
  pred = (V[3] > V[2] && V[2] > V[1]); ok = pred && (U[3] > U[2] && U[2] > U[1]);
  printf "  order: isolated <v_t> %.4f < %.4f < %.4f (n = 0.5, 1, 1.5) %s; measured U %.4f < %.4f < %.4f: %s\n",
    V[1], V[2], V[3], pred ? "as X(n) predicts" : "NOT as X(n) predicts", U[1], U[2], U[3], ok ? "PASS" : "FAIL"; exit !ok }' speeds.dat ||
  fail "settling speeds not in the predicted order"
[ $status -eq 0 ] && echo "suspension-settle: (1) gap histories, (2) settling speeds, (3) contact delay by the film: PASS"
[ $status -eq 0 ] && echo "suspension-settle: (4) all $natoms atoms kept, no NaN, all spheres above the floor, sediment formed: PASS"

# (5) 1 rank vs NP ranks from the restart
echo "suspension-settle: (5) 500 steps from the restart at t <v_t> = $restart_tv, 1 rank vs $NP ranks, max relative thermo difference:"
for n in $ns; do
  lmp_run log.cmp1.n$n "$LMP" -in "$here/in.settle-compare" -var n $n $geom -var Klub $KLUB -var restart_file settle.n$n.restart
  lmp_run log.cmp$NP.n$n $MPIRUN -np "$NP" "$LMP" -in "$here/in.settle-compare" -var n $n $geom -var Klub $KLUB \
    -var restart_file settle.n$n.restart
  r=$(maxrel log.cmp1.n$n log.cmp$NP.n$n)
  ncon=$(thermo_rows log.cmp1.n$n | tail -n 1 | awk '{print $8}')
  if awk -v r=$r 'BEGIN{exit !(r <= 1e-10)}'; then res=PASS; else res=FAIL; fail "n = $n: 1 vs $NP ranks differ by $r"; fi
  echo "  n = $n: $r ($ncon contacts at the end) $res"
done

# (6) KOKKOS
if [ "${KOKKOS:-0}" = 1 ]; then
  # a style from a plugin is not in `lmp -h`: ask LAMMPS to create it instead
  printf 'atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\npair_style squeeze/powerlaw/kk\n' > has_kk.in
  if OMP_NUM_THREADS=1 "$LMP" -k on t 1 -sf kk -in has_kk.in -log none -screen none > /dev/null 2>&1; then
    export OMP_PROC_BIND=${OMP_PROC_BIND:-false} OMP_NUM_THREADS=2
    KK="-k on t 2 -sf kk"
    echo "suspension-settle: (6) KOKKOS ($KK, 1 rank): 500 steps from the restart against the CPU style, max relative thermo difference:"
    for n in $ns; do
      lmp_run log.cmpkk.n$n "$LMP" $KK -in "$here/in.settle-compare" -var n $n $geom -var Klub $KLUB \
        -var restart_file settle.n$n.restart
      grep -q "kokkos_device" log.cmpkk.n$n || fail "n = $n: no Kokkos neighbour list in log.cmpkk.n$n"
      r=$(maxrel log.cmp1.n$n log.cmpkk.n$n)
      if awk -v r=$r 'BEGIN{exit !(r <= 1e-10)}'; then res=PASS; else res=FAIL; fail "n = $n: kk vs CPU differ by $r"; fi
      echo "  n = $n: $r $res"
    done
    lmp_run log.settle.kk.n1 "$LMP" $KK -in "$here/in.suspension-settle" -var n 1 $geom -var Klub $KLUB -var tv $tv \
      -var out settle.kk.n1.dat
    vt1=$(awk '/^INIT/{print $9}' log.settle.n1)
    Ukk=$(awk -v v=$vt1 -v a=$win_lo -v b=$win_hi '!/^#/ && $1 * v >= a && $1 * v <= b {s += -$4; k++} END {printf "%.6g", s / k}' settle.kk.n1.dat)
    phikk=$(awk '/^FINAL/{print $11}' log.settle.kk.n1)
    atkk=$(awk '/^FINAL/{print $5}' log.settle.kk.n1)
    U1=$(awk '$1 == 1 {print $2}' speeds.dat); phi1=$(awk '/^FINAL/{print $11}' log.settle.n1)
    if awk -v a=$Ukk -v b=$U1 -v p=$phikk -v q=$phi1 -v at=$atkk -v N=$natoms 'BEGIN{d1 = (a - b) / b; d2 = (p - q) / q;
         if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2; exit !(d1 < 0.02 && d2 < 0.02 && at == N)}'; then res=PASS
    else res=FAIL; fail "n = 1 with kk: U $Ukk (CPU $U1), packing $phikk (CPU $phi1), atoms $atkk"; fi
    echo "  n = 1 settling with kk: U = $Ukk (CPU $U1), final packing $phikk (CPU $phi1), $atkk atoms: $res"
  else
    echo "suspension-settle: (6) KOKKOS=1 but $LMP has no pair style squeeze/powerlaw/kk: kk runs skipped"
  fi
fi

if command -v gnuplot > /dev/null; then
  vts=$(for n in $ns; do awk '/^INIT/{printf "%s ", $9}' log.settle.n$n; done)
  gnuplot <<GP
set terminal pngcairo size 1600,500 noenhanced font ",10"
set output "$work/suspension-settle.png"
set multiplot layout 1,3 title "settling in a power-law fluid, K = $K, g = $G: squeeze/powerlaw film + granular contacts + one-body drag 3 pi K d^(2-n) U^n X(n)"
vt(i) = word("$vts", i) + 0
set title "$label"
set xlabel "t <v_t>  (diameters an isolated sphere settles)"
set ylabel "height of the centre of mass"
set key top right
plot for [i = 1:3] "settle.n".word("$ns", i).".dat" u (\$1 * vt(i)):2 w l lw 2 lc i t "n = ".word("$ns", i)
set title "contacts with the film (solid) and without it (Klub = 0, dashed)"
set ylabel "contacts"
set key top left
set xrange [0:2.5]
plot for [i = 1:3] "settle.n".word("$ns", i).".dat" u (\$1 * vt(i)):6 w l lw 2 lc i t "n = ".word("$ns", i), \
     for [i = 1:3] "dry.n".word("$ns", i).".dat" u (\$1 * vt(i)):6 w l lw 1 dt 2 lc i notitle
unset xrange
set title "one sphere onto a fixed one: LAMMPS (dots), ODE (lines), no film (dashed)"
set xlabel "t"
set ylabel "gap / R1"
set logscale y
set key top right
plot for [i = 1:3] "approach.n".word("$ns", i).".table" u 1:2 every 20 w p pt 7 ps 0.5 lc i t "n = ".word("$ns", i), \
     for [i = 1:3] "approach.n".word("$ns", i).".table" u 1:3 w l lw 1 lc i notitle, \
     for [i = 1:3] "approach.n".word("$ns", i).".table" u 1:4 w l lw 1 dt 2 lc i notitle
unset multiplot
GP
  echo "suspension-settle: plot written to $work/suspension-settle.png (copy it to examples/suspension-settle/ to update the committed one)"
fi
awk -v a=$t_start -v b=$(date +%s.%N) 'BEGIN{printf "suspension-settle: run time %.1f s\n", b - a}'
[ $status -eq 0 ] && echo "suspension-settle: all checks passed" || echo "suspension-settle: CHECKS FAILED"
exit $status
