#!/usr/bin/env bash
# Regenerates the shipped coefficient files with the bundled fitter (build/squeeze-fit).
set -euo pipefail
cd "$(dirname "$0")/.."
fit=${1:-build/squeeze-fit}
"$fit" fit --form OCTAVE --n 0:3:0.05 -o potentials/squeeze-default.sqz
"$fit" fit --form A5 --n 0:1.5:0.1 -o potentials/squeeze-paper-A5.sqz
