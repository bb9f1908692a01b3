#!/bin/bash
# Runs the command lines of README.md and doc/pair_squeeze_powerlaw.rst as they are written:
#  - every indented squeeze-fit line of README (in a work folder where build/ is the build tree)
#  - every LAMMPS snippet (README's "Example:" block, each group of the doc page's Examples) in a
#    deck of four spheres closing in on each other through gaps of 0.02, dt = 1e-4: LAMMPS must
#    end without error, keep all atoms and lose kinetic energy (the film only dissipates)
# Usage: doc_commands.sh ROOT BUILD WORK [LMP]  (LMP default BUILD/lmp)
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
root=$1 build=$2 work=$3 lmp=${4:-$2/lmp}
rm -rf "$work" && mkdir -p "$work" && cd "$work"
ln -s "$build" build
status=0
fail() { echo "doc_commands: FAIL: $*"; status=1; }

# 1. the fitter lines of README
awk '/^    (build\/squeeze-fit|echo .*\| *build\/squeeze-fit)/ { sub(/^    /, ""); sub(/ +#.*$/, ""); print }' \
  "$root/README.md" > fitter-lines.txt
[ "$(wc -l < fitter-lines.txt)" -ge 5 ] || fail "README: fewer than 5 squeeze-fit lines found"
while IFS= read -r line; do
  if bash -c "$line" > out.txt 2>&1; then echo "doc_commands: ok: $line"; else fail "$line"; cat out.txt; fi
done < fitter-lines.txt

# 2. the LAMMPS snippets: README's Example block, then the doc page's Examples groups
awk '/^Example:/ {on = 1; next} on && /^[A-Z]/ {exit} on && /^    / {sub(/^    /, ""); print}' \
  "$root/README.md" > snippet.readme
awk '/^Examples$/ {on = 1; next} on && /^Description$/ {exit}
     on && /^   [^ ]/ {sub(/^   /, ""); print > ("snippet.doc" n); seen = 1; next}
     on && seen && /^$/ {n++; seen = 0}' "$root/doc/pair_squeeze_powerlaw.rst"
for snippet in snippet.readme snippet.doc*; do
  [ -s "$snippet" ] || continue
  # a file the snippet names is made as its comment says ("made by: squeeze-fit ...")
  made=$(sed -n 's/^# *[^ ]* made by: squeeze-fit /build\/squeeze-fit /p' "$snippet")
  [ -z "$made" ] || bash -c "$made" > /dev/null 2>&1 || fail "$snippet: $made"
  deck=$snippet.in
  {
    echo "units lj"
    grep -E '^(atom_style|comm_modify)' "$snippet" || true
    grep -q '^atom_style' "$snippet" || echo "atom_style sphere"
    grep -q '^comm_modify' "$snippet" || echo "comm_modify vel yes"
    cat <<'DECK'
atom_modify map array
boundary f f f
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single -0.51 -0.51 0 units box
create_atoms 1 single 0.51 -0.51 0 units box
create_atoms 1 single 0.51 0.51 0 units box
create_atoms 1 single -0.51 0.51 0 units box
set type 1 diameter 1.0
set atom 1 vx 0.25 vy 0.25
set atom 2 vx -0.25 vy 0.25
set atom 3 vx -0.25 vy -0.25
set atom 4 vx 0.25 vy -0.25
DECK
    grep -vE '^(atom_style|comm_modify|#)' "$snippet"
    cat <<'DECK'
fix 1 all nve/sphere
timestep 1e-4
thermo_style custom step atoms ke
thermo_modify lost error norm no
thermo 500
run 3000
DECK
  } > "$deck"
  if ! "$lmp" -in "$deck" -log "$snippet.log" -screen none -echo none; then
    fail "$snippet: LAMMPS stopped"; tail -n 5 "$snippet.log"; continue
  fi
  # kinetic energy at the first and last thermo line, four atoms kept
  read -r atoms ke0 ke1 < <(awk '$1 == "Step" {on = 1; next} on && $1 ~ /^[0-9]+$/ {if (!n++) k0 = $3; a = $2; k1 = $3}
                                 on && /^Loop/ {on = 0} END {print a, k0, k1}' "$snippet.log")
  if [ "$atoms" = 4 ] && awk -v a=$ke0 -v b=$ke1 'BEGIN {exit !(b <= a && b < 0.9 * a)}'; then
    echo "doc_commands: ok: $snippet ($(grep -m1 pair_style "$snippet")): KE $ke0 -> $ke1"
  else
    fail "$snippet: atoms $atoms, KE $ke0 -> $ke1"
  fi
done
[ $status -eq 0 ] && echo "doc_commands: all README and doc page commands ran" || echo "doc_commands: FAILED"
exit $status
