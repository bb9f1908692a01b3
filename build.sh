#!/usr/bin/env bash
# squeeze-powerlaw set-up: installs the Debian packages it needs, fetches one LAMMPS release as
# Debian source packages (or uses LAMMPS_SOURCE_DIR), builds LAMMPS with our styles, the fitter,
# the benchmark and all tests, then runs the main example. A second run reuses what is built.
#
#   ./build.sh                        LAMMPS 29 Sep 2021 (update 2) + Kokkos 3.4.01, styles compiled
#                                     in, into build/
#   LAMMPS_RELEASE=2025 ./build.sh    LAMMPS 4 Feb 2025 + Kokkos 4.5.01, built as a user would
#                                     (shared library, PLUGIN, KOKKOS), our styles loaded as the
#                                     plugin build-2025/plugin/squeezeplugin.so, into build-2025/
#   LAMMPS_RELEASE=2026 ./build.sh    LAMMPS 4 Jul 2026, CPU only, styles compiled in, into build-2026/
#   LAMMPS_SOURCE_DIR=/path ./build.sh   your LAMMPS tree (any of the three), styles compiled in
#                                     (the tree is not modified); KOKKOS where it has lib/kokkos
#                                     and is older than 2026 (SQUEEZE_KOKKOS=ON|OFF overrides)
set -euo pipefail
cd "$(dirname "$0")"
top=$(pwd)
jobs=${JOBS:-$(nproc)}
release=${LAMMPS_RELEASE:-2021}
# third-party sources no registry serves (Kokkos 4.5.01 for 2025): SQUEEZE_VENDOR_DIR, else the
# workspace's shared/vendor beside this checkout
vendor=${SQUEEZE_VENDOR_DIR:-}
if [ -z "$vendor" ]; then
  for candidate in "$top/../shared/vendor" "$top/../../shared/vendor" /work/shared/vendor; do
    [ -f "$candidate/kokkos-4.5.01.tar.gz" ] && { vendor=$candidate; break; }
  done
fi
vendor=${vendor:-$top/../shared/vendor}

case "$release" in
  2021) build=${BUILD_DIR:-build} ;;
  2025 | 2026) build=${BUILD_DIR:-build-$release} ;;
  *) echo "build.sh: LAMMPS_RELEASE=$release: expected 2021, 2025 or 2026" >&2; exit 2 ;;
esac
mkdir -p "$build"
build=$(cd "$build" && pwd)

bash scripts/install-deps.sh

# unpack_lammps TARBALL DEST: cmake/, src/, lib/, unittest/, potentials/ and examples/plugins of a
# LAMMPS tarball (with or without a top-level folder, as Debian's differ)
unpack_lammps() {
  local tarball=$1 dest=$2 strip=0 first
  first=$(tar -tf "$tarball" 2>/dev/null | head -n 1 || true)
  case "$first" in */*) [ "${first%%/*}" != cmake ] && [ "${first%%/*}" != src ] && strip=1 ;; esac
  local parts=(cmake src lib unittest potentials examples/plugins)
  [ $strip -eq 1 ] && parts=("${parts[@]/#/*/}")
  mkdir -p "$dest"
  tar -xf "$tarball" -C "$dest" --strip-components=$strip --wildcards "${parts[@]}"
}

mode=intree
kokkos_src=""
if [ -n "${LAMMPS_SOURCE_DIR:-}" ]; then
  lammps_dir=$(cd "$LAMMPS_SOURCE_DIR" && pwd)
  year=$(sed -n 's/^#define LAMMPS_VERSION "[0-9]* [A-Za-z]* \([0-9]*\)".*/\1/p' "$lammps_dir/src/version.h")
  if [ -z "${SQUEEZE_KOKKOS:-}" ]; then
    SQUEEZE_KOKKOS=OFF
    [ -d "$lammps_dir/lib/kokkos/core" ] && [ "${year:-0}" -lt 2026 ] && SQUEEZE_KOKKOS=ON
  fi
else
  bash scripts/fetch-sources.sh "$release" "$build/_sources"
  lammps_dir=$build/lammps-src
  if [ ! -f "$lammps_dir/.prepared" ]; then
    echo "build.sh: unpacking LAMMPS ($release) into $lammps_dir"
    rm -rf "$lammps_dir"
    unpack_lammps "$(ls "$build"/_sources/lammps.dl/lammps_*.orig.tar.*)" "$lammps_dir"
    case "$release" in
      2021)  # Kokkos 3.4.01, as Debian's trilinos ships it
        mkdir -p "$lammps_dir/lib/kokkos"
        tar -xzf "$build"/_sources/trilinos.dl/trilinos_*.orig.tar.gz -C "$lammps_dir/lib/kokkos" \
            --strip-components=3 --wildcards '*/packages/kokkos/*' ;;
      2025)  # Debian strips lib/kokkos; 4.5.01 is the version this release bundles and requires
        [ -f "$vendor/kokkos-4.5.01.tar.gz" ] || { echo "build.sh: $vendor/kokkos-4.5.01.tar.gz is missing" >&2; exit 1; }
        mkdir -p "$lammps_dir/lib/kokkos"
        tar -xzf "$vendor/kokkos-4.5.01.tar.gz" -C "$lammps_dir/lib/kokkos" --strip-components=1 ;;
    esac
    touch "$lammps_dir/.prepared"
  fi
  case "$release" in
    2021) SQUEEZE_KOKKOS=${SQUEEZE_KOKKOS:-ON} ;;
    2025) SQUEEZE_KOKKOS=${SQUEEZE_KOKKOS:-ON}; mode=plugin ;;
    2026) SQUEEZE_KOKKOS=OFF ;;  # its KOKKOS needs Kokkos >= 5.1 and C++20: none here
  esac
fi

if [ "$mode" = plugin ]; then
  # LAMMPS as a user builds it (shared library, PLUGIN), with no styles of ours in it
  kk_args=(-D PKG_KOKKOS="$SQUEEZE_KOKKOS")
  [ "$SQUEEZE_KOKKOS" = ON ] && kk_args+=(-D Kokkos_ENABLE_OPENMP=on -D Kokkos_ENABLE_SERIAL=on)
  cmake -S "$lammps_dir/cmake" -B "$build/lammps" -D CMAKE_BUILD_TYPE=Release -D BUILD_SHARED_LIBS=on \
        -D BUILD_MPI=on -D BUILD_OMP=on -D PKG_PLUGIN=on -D PKG_GRANULAR=on -D PKG_COLLOID=on \
        -D BUILD_TOOLS=off -D ENABLE_TESTING=off "${kk_args[@]}" >"$build/lammps-configure.log" \
    || { tail -n 40 "$build/lammps-configure.log"; exit 1; }
  cmake --build "$build/lammps" -j"$jobs"
  bash scripts/build-plugin.sh "$lammps_dir" "$build/lammps" "$build/plugin"
  cmake -S . -B "$build" -DSQUEEZE_LAMMPS_DIR="$lammps_dir" -DSQUEEZE_LAMMPS_BUILD_DIR="$build/lammps" \
        -DSQUEEZE_PLUGIN_DIR="$build/plugin" ${CMAKE_EXTRA_ARGS:-}
  export LAMMPS_PLUGIN_PATH=$build/plugin
  # build-2025/lmp: that LAMMPS with our plugin on its path, as build/lmp is for 2021
  cat > "$build/lmp" <<LMP
#!/bin/sh
# LAMMPS $release built without our styles, with squeezeplugin.so loaded at start
LAMMPS_PLUGIN_PATH=$build/plugin\${LAMMPS_PLUGIN_PATH:+:\$LAMMPS_PLUGIN_PATH} exec "$build/lammps/lmp" "\$@"
LMP
  chmod +x "$build/lmp"
  lmp=$build/lmp
else
  kk_args=(-DSQUEEZE_KOKKOS="$SQUEEZE_KOKKOS")
  cmake -S . -B "$build" -DSQUEEZE_LAMMPS_DIR="$lammps_dir" "${kk_args[@]}" ${CMAKE_EXTRA_ARGS:-}
  lmp=$build/lmp
fi
cmake --build "$build" -j"$jobs"

echo "build.sh: LAMMPS $release ($mode), KOKKOS $SQUEEZE_KOKKOS: $lmp, $build/squeeze-fit, $build/squeeze-bench"
if [ -x "$lmp" ] && [ -f examples/two-spheres/in.two-spheres ]; then
  echo "build.sh: running the main example (examples/two-spheres)"
  bash examples/two-spheres/run.sh "$lmp"
fi
