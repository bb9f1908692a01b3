#!/bin/bash
# The one-body drag factor X(n) that settle.drag gives LAMMPS, against the unbounded-fluid values
# that bench/drag-factor.py computes (a fresh run at n = 0.5, 1, 1.5, and its committed table
# doc/drag-factor.csv), and the computed values against independent variational bounds:
#  - the deck's X (its fit) within 1e-3 of the computed X, and X(1) = 1 to 1e-12;
#  - the committed table equal to a fresh run (1e-8: the table is what the script prints);
#  - at n = 1.5, between the lower bound 0.2476 (complementary principle, statically admissible
#    stresses) and the upper bound 0.26414 (a minimum-dissipation Ritz field of another basis),
#    both computed independently of bench/drag-factor.py; the closed form used before (0.496,
#    Renaud et al. 2004) lies outside them;
#  - n = 2 (no finite drag in an unbounded fluid) stops the deck with an error naming n.
# Writes drag.csv (n, X computed) into the working folder for run.sh.
#   bash check_drag.sh LMP        (in a work folder)
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
LMP=$(readlink -f "${1:?usage: check_drag.sh LMP}")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
status=0
fail() { echo "settle drag: FAIL: $*"; status=1; }

/usr/bin/python3 -c "import numpy" 2> /dev/null ||
  { echo "settle drag: FAIL: python3 with numpy is needed (scripts/install-deps.sh installs python3-numpy)"; exit 1; }
/usr/bin/python3 "$root/bench/drag-factor.py" --n 0.5,1,1.5 --csv drag.csv > drag.log ||
  { cat drag.log; echo "settle drag: FAIL: bench/drag-factor.py"; exit 1; }

# the deck's X(n): settle.drag needs a box, atoms and the group mobile
x_of_deck() {
  cat > drag.in <<EOF
units lj
atom_style sphere
region b block 0 4 0 4 0 4
create_box 1 b
create_atoms 1 single 2 2 2
group mobile type 1
variable n index $1
variable K index 1.0
variable g index 18.0
include $here/settle.drag
print "DRAG X \$(v_X:%.15g)"
EOF
  "$LMP" -in drag.in -log drag.lmp.log -screen none -echo none > /dev/null 2>&1 || return 1
  awk '/^DRAG X/ {print $3}' drag.lmp.log
}

echo "settle drag: X(n) of settle.drag against bench/drag-factor.py (unbounded fluid, creeping flow)"
printf "  %-4s %12s %12s %12s %10s %10s\n" n 'X deck' 'X computed' 'X table' 'deck err' 'table err'
for n in 0.5 1 1.5; do
  xd=$(x_of_deck $n) || { fail "n = $n: LAMMPS stopped on settle.drag"; continue; }
  xc=$(awk -F, -v n=$n 'NR > 1 && $1 + 0 == n + 0 {print $2}' drag.csv)
  xt=$(awk -F, -v n=$n 'NR > 1 && $1 + 0 == n + 0 {print $2}' "$root/doc/drag-factor.csv")
  [ -n "$xc" ] && [ -n "$xt" ] || { fail "n = $n: no computed or tabulated X"; continue; }
  read -r ed et <<< "$(awk -v d=$xd -v c=$xc -v t=$xt 'BEGIN {a = d / c - 1; b = t / c - 1;
    printf "%.2e %.2e", (a < 0 ? -a : a), (b < 0 ? -b : b)}')"
  printf "  %-4s %12.8f %12.8f %12.8f %10s %10s\n" $n $xd $xc $xt $ed $et
  awk -v e=$ed 'BEGIN {exit !(e <= 1e-3)}' || fail "n = $n: deck X = $xd, computed $xc (limit 1e-3)"
  awk -v e=$et 'BEGIN {exit !(e <= 1e-8)}' || fail "n = $n: doc/drag-factor.csv has $xt, the script prints $xc"
  if [ $n = 1 ]; then
    awk -v d=$xd 'BEGIN {e = d - 1; exit !(e < 1e-12 && e > -1e-12)}' || fail "n = 1: deck X = $xd, not 1 (Stokes)"
  fi
  if [ $n = 1.5 ]; then
    if awk -v c=$xc 'BEGIN {exit !(c >= 0.2476 && c <= 0.26414 * (1 + 1e-4))}'; then
      echo "  n = 1.5: computed X = $xc within the independent bounds 0.2476 .. 0.26414 (closed form 0.496 is not)"
    else
      fail "n = 1.5: computed X = $xc outside the independent bounds 0.2476 .. 0.26414"
    fi
  fi
done

# n = 2: an unbounded fluid has no finite drag; the deck must refuse it, naming n
if x_of_deck 2.0 > /dev/null; then
  fail "n = 2: settle.drag ran; it must stop (no finite drag for n >= 2)"
elif grep -q "settle.drag: ERROR: flow index n = 2.0 is outside 0.2 <= n <= 1.9" drag.lmp.log; then
  echo "  n = 2: the deck stops with: $(grep -m1 'settle.drag: ERROR' drag.lmp.log | cut -c1-90)..."
else
  fail "n = 2: LAMMPS stopped without settle.drag's message"; tail -n 3 drag.lmp.log
fi
[ $status -eq 0 ] && echo "settle drag: PASS" || echo "settle drag: FAILED"
exit $status
