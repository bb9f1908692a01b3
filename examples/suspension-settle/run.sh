#!/bin/bash
# 392 polydisperse spheres (diameter 0.8..1.2) settling under gravity onto a floor of 100 frozen
# spheres in power-law fluids n = 0.5, 1, 1.5 with the same K, on 2 MPI ranks: contacts by pair
# granular, lubrication by squeeze/powerlaw (hybrid/overlay), one-body power-law Stokes drag.
# Checks and prints:
#  (1) the settling speed of the suspension above the sediment against the isolated-sphere
#      speed v_t = R (2 rho g R / (9 K))^(1/n) averaged over the spheres, for each n, and its
#      order in n (2 rho g R / (9 K) = 1.5 > 1: the shear-thinning fluid lets them fall fastest);
#      U / v_t < 1 is the hindrance by the near-field lubrication between spheres (the model
#      has no long-range hydrodynamics), largest for n < 1;
#  (2) no lost atoms, no NaN/inf, no sphere below the floor, a sediment of packing 0.55..0.72;
#  (3) 1 rank against 2 ranks over 500 steps from a restart in mid-settling (contacts and
#      lubricated pairs active): thermo equal to 1e-10 relative (chaotic divergence later on is
#      expected and not checked).
# KOKKOS=1: also (4) the same 500-step reruns with -k on t 2 -sf kk (1 rank) against the CPU
# style to 1e-10, and the n = 1 settling with -sf kk against the CPU run (settling speed and
# packing to 2%); skipped with a message if this lmp has no squeeze/powerlaw/kk.
# Plots suspension-settle.png (centre-of-mass height and packing estimate against time).
# Exits non-zero on failure.    bash run.sh path/to/lmp      (NP=2 ranks by default)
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
RESTART_AT=6000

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

echo "suspension-settle: 392 spheres (d 0.8..1.2, rho 1) + 100-sphere floor, box 10x10, K = 1, g = 13.5,"
echo "  dt = 6e-4, 20000 steps (t = 12), squeeze/powerlaw gapcut 0.25 smin 0.02 vreg 1e-3, $NP MPI ranks"
for n in $ns; do
  lmp_run log.settle.n$n $MPIRUN -np "$NP" "$LMP" -in "$here/in.suspension-settle" -var n $n \
    -var out settle.n$n.dat -var restart_at $RESTART_AT -var restart_file settle.n$n.restart
done

# (1) settling speed, (2) sanity, per n
echo "suspension-settle: (1) settling speed U = -<vz> of the spheres above z = 6, averaged over 1 <= t <= 3,"
echo "  against the isolated-sphere speed <v_t>; t(phi > 0.6): time the packing estimate passes 0.6"
printf "  %-4s %10s %10s %8s %10s %8s %8s %9s\n" n U '<v_t>' U/v_t 't(phi>.6)' phi_end zmin contacts
: > speeds.dat
for n in $ns; do
  log=log.settle.n$n dat=settle.n$n.dat
  vt=$(awk '/^INIT/{print $9}' $log); natoms=$(awk '/^INIT/{print $5}' $log)
  read -r atoms zcm phi zmin contacts <<< "$(awk '/^FINAL/{print $5, $9, $11, $13, $15}' $log)"
  U=$(awk '!/^#/ && $1 >= 1 && $1 <= 3 {s += -$4; k++} END {printf "%.6g", (k ? s / k : 0)}' $dat)
  t6=$(awk '!/^#/ && $7 > 0.6 {print $1; exit}' $dat)
  ratio=$(awk -v u=$U -v v=$vt 'BEGIN{printf "%.4f", u / v}')
  printf "  %-4s %10.5f %10.5f %8s %10s %8.4f %8.4f %9s\n" $n $U $vt $ratio "${t6:-none}" $phi $zmin $contacts
  echo "$n $U $vt" >> speeds.dat
  awk -v r=$ratio 'BEGIN{exit !(r > 0.85 && r < 1.1)}' || fail "n = $n: U/<v_t> = $ratio outside 0.85..1.1"
  # (2)
  [ "$atoms" = "$natoms" ] || fail "n = $n: $atoms atoms at the end ($natoms created): lost atoms"
  if thermo_rows $log | awk -v N=$natoms '$2 != N {exit 1}' && ! grep -qiE 'nan|inf' <(thermo_rows $log) $dat; then :
  else fail "n = $n: NaN/inf or lost atoms in the thermo output"; fi
  grep -q "WARNING: Lost atoms" $log && fail "n = $n: lost atoms"
  awk -v z=$zmin -v p=$phi 'BEGIN{exit !(z > 0.4 && p > 0.55 && p < 0.72)}' ||
    fail "n = $n: zmin = $zmin (must be > 0.4: none through the floor), packing $phi (0.55..0.72)"
done
awk '{U[NR] = $2; V[NR] = $3} END {
  ok = (U[1] > U[2] && U[2] > U[3]);
  printf "  order in n: U(0.5) = %.4f > U(1) = %.4f > U(1.5) = %.4f: %s; U(n)/U(1) = %.3f, 1, %.3f (isolated: %.3f, 1, %.3f)\n",
    U[1], U[2], U[3], ok ? "PASS" : "FAIL", U[1]/U[2], U[3]/U[2], V[1]/V[2], V[3]/V[2]; exit !ok }' speeds.dat ||
  fail "settling speeds not ordered by n"
[ $status -eq 0 ] && echo "suspension-settle: (1) settling speeds: PASS"
[ $status -eq 0 ] && echo "suspension-settle: (2) all $natoms atoms kept, no NaN, all spheres above the floor, sediment formed: PASS"

# (3) 1 rank vs NP ranks from the restart
echo "suspension-settle: (3) 500 steps from the restart at step $RESTART_AT (t = 3.6), 1 rank vs $NP ranks, max relative thermo difference:"
for n in $ns; do
  lmp_run log.cmp1.n$n "$LMP" -in "$here/in.settle-compare" -var n $n -var restart_file settle.n$n.restart
  lmp_run log.cmp$NP.n$n $MPIRUN -np "$NP" "$LMP" -in "$here/in.settle-compare" -var n $n -var restart_file settle.n$n.restart
  r=$(maxrel log.cmp1.n$n log.cmp$NP.n$n)
  ncon=$(thermo_rows log.cmp1.n$n | tail -n 1 | awk '{print $8}')
  if awk -v r=$r 'BEGIN{exit !(r <= 1e-10)}'; then res=PASS; else res=FAIL; fail "n = $n: 1 vs $NP ranks differ by $r"; fi
  echo "  n = $n: $r ($ncon contacts at the end) $res"
done

# (4) KOKKOS
if [ "${KOKKOS:-0}" = 1 ]; then
  help=$("$LMP" -h)
  if grep -q 'squeeze/powerlaw/kk' <<< "$help"; then
    export OMP_PROC_BIND=${OMP_PROC_BIND:-false} OMP_NUM_THREADS=2
    KK="-k on t 2 -sf kk"
    echo "suspension-settle: (4) KOKKOS ($KK, 1 rank): 500 steps from the restart against the CPU style, max relative thermo difference:"
    for n in $ns; do
      lmp_run log.cmpkk.n$n "$LMP" $KK -in "$here/in.settle-compare" -var n $n -var restart_file settle.n$n.restart
      grep -q "kokkos_device" log.cmpkk.n$n || fail "n = $n: no Kokkos neighbour list in log.cmpkk.n$n"
      r=$(maxrel log.cmp1.n$n log.cmpkk.n$n)
      if awk -v r=$r 'BEGIN{exit !(r <= 1e-10)}'; then res=PASS; else res=FAIL; fail "n = $n: kk vs CPU differ by $r"; fi
      echo "  n = $n: $r $res"
    done
    lmp_run log.settle.kk.n1 "$LMP" $KK -in "$here/in.suspension-settle" -var n 1 -var out settle.kk.n1.dat
    Ukk=$(awk '!/^#/ && $1 >= 1 && $1 <= 3 {s += -$4; k++} END {printf "%.6g", s / k}' settle.kk.n1.dat)
    phikk=$(awk '/^FINAL/{print $11}' log.settle.kk.n1)
    atkk=$(awk '/^FINAL/{print $5}' log.settle.kk.n1)
    U1=$(awk '$1 == 1 {print $2}' speeds.dat); phi1=$(awk '/^FINAL/{print $11}' log.settle.n1)
    if awk -v a=$Ukk -v b=$U1 -v p=$phikk -v q=$phi1 -v at=$atkk -v N=$natoms 'BEGIN{d1 = (a - b) / b; d2 = (p - q) / q;
         if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2; exit !(d1 < 0.02 && d2 < 0.02 && at == N)}'; then res=PASS
    else res=FAIL; fail "n = 1 with kk: U $Ukk (CPU $U1), packing $phikk (CPU $phi1), atoms $atkk"; fi
    echo "  n = 1 settling with kk: U = $Ukk (CPU $U1), final packing $phikk (CPU $phi1), $atkk atoms: $res"
  else
    echo "suspension-settle: (4) KOKKOS=1 but $LMP has no pair style squeeze/powerlaw/kk: kk runs skipped"
  fi
fi

if command -v gnuplot > /dev/null; then
  gnuplot <<GP
set terminal pngcairo size 1100,480 noenhanced
set output "$work/suspension-settle.png"
set multiplot layout 1,2 title "392 polydisperse spheres settling onto a floor in a power-law fluid, K = 1 (squeeze/powerlaw + granular + power-law drag)"
set xlabel "time (LJ units)"
set ylabel "height of the centre of mass"
set key top right
plot for [n in "$ns"] "settle.n".n.".dat" u 1:2 w l lw 2 t "n = ".n
set ylabel "packing estimate  V_spheres / (A 2 (z_cm - 0.5))"
set key bottom right
plot for [n in "$ns"] "settle.n".n.".dat" u 1:7 w l lw 2 t "n = ".n
unset multiplot
GP
  echo "suspension-settle: plot written to $work/suspension-settle.png (copy it to examples/suspension-settle/ to update the committed one)"
fi
awk -v a=$t_start -v b=$(date +%s.%N) 'BEGIN{printf "suspension-settle: run time %.1f s\n", b - a}'
[ $status -eq 0 ] && echo "suspension-settle: all checks passed" || echo "suspension-settle: CHECKS FAILED"
exit $status
