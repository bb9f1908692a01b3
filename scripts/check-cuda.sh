#!/usr/bin/env bash
# check-cuda.sh [BUILD_DIR]: compile-only check that squeeze/powerlaw/kk and the physics core
# build for a CUDA build of Kokkos; no GPU is needed, nothing runs.
#  1. nvcc: Debian bookworm's nvidia-cuda-toolkit 11.8 (non-free), installed through a private apt
#     list (Components: main contrib non-free; the archive URI is the one this machine's apt
#     sources use), with g++-11, the newest host compiler that nvcc 11.8 accepts. NVCC=/path
#     uses another nvcc instead (and NVCC_CCBIN its host compiler).
#  2. LAMMPS 4 Feb 2025 with Kokkos 4.5.01 (as LAMMPS_RELEASE=2025 ./build.sh unpacks them) is
#     configured with Kokkos_ENABLE_CUDA for KOKKOS_ARCH (default HOPPER90, an H100) and our styles
#     compiled in, through Kokkos's nvcc_wrapper; then only our translation units are compiled:
#     src/KOKKOS/pair_squeeze_powerlaw_kokkos.cpp (device kernels, device tables, NeedDup /
#     AtomicDup scatter, the tau reduction functor) and src/pair_squeeze_powerlaw.cpp.
#  3. tests/cuda_compile_check.cu: the kernel code of the core as plain CUDA device code, with
#     warnings as errors (no host call reachable from a kernel).
# SPDX-License-Identifier: GPL-2.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
top=$(pwd)
out=${1:-build-cuda}
arch=${KOKKOS_ARCH:-HOPPER90}
mkdir -p "$out"
out=$(cd "$out" && pwd)

nvcc=${NVCC:-}
ccbin=${NVCC_CCBIN:-}
if [ -z "$nvcc" ]; then
  if ! dpkg-query -W -f='${Status}' nvidia-cuda-toolkit 2>/dev/null | grep -q "install ok installed" ||
     ! command -v g++-11 >/dev/null; then
    uri=$(awk '/^URIs:/ { for (i = 2; i <= NF; i++) print $i }' /etc/apt/sources.list.d/*.sources 2>/dev/null |
          grep -E '/debian/?$' | head -n 1 || true)
    [ -n "$uri" ] || uri=${DEBIAN_ARCHIVE_URI:?no Debian archive in /etc/apt/sources.list.d: set DEBIAN_ARCHIVE_URI}
    apt_dir="$out/apt"
    mkdir -p "$apt_dir/lists/partial"
    cat > "$apt_dir/nonfree.sources" <<SRC
Types: deb
URIs: $uri
Suites: bookworm
Components: main contrib non-free
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    apt_opts=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$apt_dir" -o Dir::State::Lists="$apt_dir/lists")
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get "${apt_opts[@]}" update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get "${apt_opts[@]}" install -y -qq --no-install-recommends \
      nvidia-cuda-toolkit g++-11
  fi
  nvcc=/usr/bin/nvcc
  ccbin=${ccbin:-/usr/bin/g++-11}
fi
echo "check-cuda: $("$nvcc" --version | tail -n 1), host compiler ${ccbin:-default}, Kokkos arch $arch"
# that nvcc's own ptxas and tools first (another CUDA in PATH may not know the same GPU archs)
export PATH=$(dirname "$(readlink -f "$nvcc")"):$(dirname "$nvcc"):$PATH
case "$arch" in
  HOPPER90) sm=90 ;; AMPERE80) sm=80 ;; AMPERE86) sm=86 ;; VOLTA70) sm=70 ;; *) sm=${CUDA_SM:?set CUDA_SM for $arch} ;;
esac

# 3. the core as CUDA device code
"$nvcc" ${ccbin:+-ccbin "$ccbin"} -std=c++17 -arch=sm_$sm -Werror all-warnings -I"$top/src" \
  -c tests/cuda_compile_check.cu -o "$out/cuda_compile_check.o"
echo "check-cuda: tests/cuda_compile_check.cu compiles as device code"

# 2. the kk translation unit against a CUDA Kokkos
lammps_src=$top/build-2025/lammps-src
if [ ! -f "$lammps_src/.prepared" ]; then
  echo "check-cuda: $lammps_src is not unpacked: run LAMMPS_RELEASE=2025 ./build.sh first" >&2
  exit 1
fi
export NVCC_WRAPPER_DEFAULT_COMPILER=${ccbin:-g++}
# the architecture also for CMake's compiler probe: nvcc_wrapper's default (sm_70) is gone in CUDA 13
cmake -S . -B "$out/build" -DSQUEEZE_LAMMPS_DIR="$lammps_src" -DSQUEEZE_KOKKOS=ON \
      -DCMAKE_CXX_COMPILER="$lammps_src/lib/kokkos/bin/nvcc_wrapper" -DKokkos_ENABLE_CUDA=ON \
      -DKokkos_ENABLE_OPENMP=OFF -DKokkos_ENABLE_SERIAL=ON -DKokkos_ARCH_"$arch"=ON -DBUILD_OMP=OFF \
      -DCMAKE_CXX_FLAGS="-arch=sm_$sm" \
      -DCUDAToolkit_ROOT="$(dirname "$(dirname "$nvcc")")" >"$out/configure.log" 2>&1 ||
  { tail -n 40 "$out/configure.log"; exit 1; }
rules=lammps/CMakeFiles/lammps.dir/build.make    # paths in it are relative to the build's top
objects=$(cd "$out/build" && grep -o 'lammps/CMakeFiles/lammps.dir/[^ :]*squeeze[^ :]*\.cpp\.o' "$rules" |
          sort -u)
[ -n "$objects" ] || { echo "check-cuda: our sources are not in the LAMMPS target" >&2; exit 1; }
for o in $objects; do
  make -C "$out/build" -f "$rules" "$o"
  echo "check-cuda: $o compiled for CUDA ($arch)"
done
