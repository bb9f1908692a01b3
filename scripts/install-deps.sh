#!/usr/bin/env bash
# Installs the Debian 12 packages squeeze-powerlaw builds with. Idempotent: skips what is there.
set -euo pipefail
packages=(build-essential cmake dpkg-dev openmpi-bin libopenmpi-dev libgsl-dev libyaml-dev
          googletest libgtest-dev libbenchmark-dev gnuplot-nox xz-utils python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
