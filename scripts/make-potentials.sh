#!/usr/bin/env bash
# Regenerates the shipped coefficient files with the bundled fitter (build/squeeze-fit).
set -euo pipefail
cd "$(dirname "$0")/.."
fit=${1:-build/squeeze-fit}
"$fit" fit --form OCTAVE --n 0:3:0.05 -o potentials/squeeze-default.sqz
# the papers' A5 on their point set X1 (eq. 14a), valid on 2 <= c <= 400
"$fit" fit --form A5 --n 0:1.5:0.1 --c 2,5,10,15,20,30,40,50,60,80,100,120,150,180,200,240,280,320,360,400 \
  -o potentials/squeeze-paper-A5.sqz
