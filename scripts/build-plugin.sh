#!/usr/bin/env bash
# build-plugin.sh LAMMPS_SRC LAMMPS_BUILD [OUT]: builds OUT/squeezeplugin.so (default
# build-plugin/) for an existing LAMMPS, made with CMake, -D PKG_PLUGIN=on and
# -D BUILD_SHARED_LIBS=on, from the tree LAMMPS_SRC in the build directory LAMMPS_BUILD. With
# KOKKOS in that LAMMPS (2021 to 2025 releases) the plugin includes squeeze/powerlaw/kk.
# Then, in an input deck:   plugin load /path/to/OUT/squeezeplugin.so
# or for every deck:        export LAMMPS_PLUGIN_PATH=/path/to/OUT
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
src=${1:?usage: build-plugin.sh LAMMPS_SRC LAMMPS_BUILD [OUT]}
bld=${2:?usage: build-plugin.sh LAMMPS_SRC LAMMPS_BUILD [OUT]}
out=${3:-build-plugin}
src=$(cd "$src" && pwd)
bld=$(cd "$bld" && pwd)
[ -f "$src/src/version.h" ] || { echo "build-plugin.sh: $src is not a LAMMPS source tree (no src/version.h)" >&2; exit 2; }
[ -f "$bld/CMakeCache.txt" ] || { echo "build-plugin.sh: $bld is not a CMake build directory (no CMakeCache.txt)" >&2; exit 2; }
compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$bld/CMakeCache.txt")
cmake -S "$here/plugin" -B "$out" -DLAMMPS_SOURCE_DIR="$src" -DLAMMPS_BUILD_DIR="$bld" \
      ${compiler:+-DCMAKE_CXX_COMPILER="$compiler"} -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$out" -j"${JOBS:-$(nproc)}"
echo "build-plugin.sh: $(cd "$out" && pwd)/squeezeplugin.so"
