#!/usr/bin/env bash
# Fetches LAMMPS 29 Sep 2021 (update 2) and Kokkos 3.4.01 as Debian bookworm source packages into
# DEST (default build/_sources), without touching the system's apt configuration.
# Prints nothing on a second run: what is there is reused.
set -euo pipefail
dest=${1:-build/_sources}
mkdir -p "$dest"
dest=$(cd "$dest" && pwd)
apt_dir="$dest/apt"
apt_opts=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$apt_dir"
          -o Dir::State::Lists="$apt_dir/lists" -o Dir::Cache="$apt_dir/cache"
          -o APT::Sandbox::User=root)
need_update=1
fetch() {  # fetch PACKAGE: download and unpack the source package into $dest/PACKAGE
  local pkg=$1
  [ -f "$dest/$pkg.done" ] && return 0
  if [ $need_update -eq 1 ]; then
    mkdir -p "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial"
    cat > "$apt_dir/src.sources" <<SRC
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    apt-get "${apt_opts[@]}" update -qq
    need_update=0
  fi
  rm -rf "$dest/$pkg.dl"; mkdir -p "$dest/$pkg.dl"
  (cd "$dest/$pkg.dl" && apt-get "${apt_opts[@]}" source --download-only "$pkg" >/dev/null)
  echo "$pkg" > "$dest/$pkg.done"
}
fetch lammps
fetch trilinos
