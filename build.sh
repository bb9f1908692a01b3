#!/usr/bin/env bash
# squeeze-powerlaw set-up: installs Debian packages, fetches LAMMPS 29 Sep 2021 (update 2) and
# Kokkos 3.4.01 as Debian bookworm source packages (or uses LAMMPS_SOURCE_DIR), builds LAMMPS with
# our styles, the fitter, the benchmark and all tests into build/, then runs the main example.
# A second run reuses what is built.
set -euo pipefail
cd "$(dirname "$0")"
top=$(pwd)
jobs=${JOBS:-$(nproc)}

bash scripts/install-deps.sh

if [ -n "${LAMMPS_SOURCE_DIR:-}" ]; then
  lammps_dir=$(cd "$LAMMPS_SOURCE_DIR" && pwd)
  [ -d "$lammps_dir/lib/kokkos/core" ] || { echo "build.sh: $lammps_dir/lib/kokkos is missing (needed for KOKKOS)"; exit 1; }
else
  bash scripts/fetch-sources.sh build/_sources
  lammps_dir=$top/build/lammps-src
  if [ ! -f "$lammps_dir/.prepared" ]; then
    echo "build.sh: unpacking LAMMPS and Kokkos sources into $lammps_dir"
    rm -rf "$lammps_dir" && mkdir -p "$lammps_dir"
    tar -xJf build/_sources/lammps.dl/lammps_*.orig.tar.xz -C "$lammps_dir" --strip-components=1 \
        --wildcards '*/cmake/*' '*/src/*' '*/lib/*' '*/unittest/*' '*/potentials/*'
    mkdir -p "$lammps_dir/lib/kokkos"
    tar -xzf build/_sources/trilinos.dl/trilinos_*.orig.tar.gz -C "$lammps_dir/lib/kokkos" \
        --strip-components=3 --wildcards '*/packages/kokkos/*'
    touch "$lammps_dir/.prepared"
  fi
fi

cmake -S . -B build -DSQUEEZE_LAMMPS_DIR="$lammps_dir" ${CMAKE_EXTRA_ARGS:-}
cmake --build build -j"$jobs"

echo "build.sh: built build/lmp, build/squeeze-fit, build/squeeze-bench"
if [ -x build/lmp ] && [ -f examples/two-spheres/in.two-spheres ]; then
  echo "build.sh: running the main example (examples/two-spheres)"
  bash examples/two-spheres/run.sh "$top/build/lmp"
fi
