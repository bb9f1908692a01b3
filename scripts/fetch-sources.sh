#!/usr/bin/env bash
# fetch-sources.sh RELEASE DEST: downloads the LAMMPS sources of one release as Debian source
# packages into DEST, through a private apt list (the system's apt configuration is not touched):
#   2021  lammps 29 Sep 2021 (update 2) + trilinos (for its packages/kokkos = Kokkos 3.4.01), bookworm
#   2025  lammps_20250204+dfsg.1.orig.tar.xz (4 Feb 2025), trixie
#   2026  lammps_20260704+dfsg.orig.tar.gz (4 Jul 2026), sid
# The archive URI is the one this machine's own apt sources use for Debian (no host is written
# here). For 2025 and 2026 the archive serves the orig tarballs but not the .dsc files, so apt's
# failure after the download is expected and the tarball itself is checked instead.
# A second run reuses what is there.
set -euo pipefail
release=${1:?usage: fetch-sources.sh 2021|2025|2026 DEST}
dest=${2:?usage: fetch-sources.sh 2021|2025|2026 DEST}
mkdir -p "$dest"
dest=$(cd "$dest" && pwd)

case "$release" in
  2021) suite=bookworm; packages=(lammps trilinos); expect='lammps_20220106*' ;;  # = 29 Sep 2021 update 2
  2025) suite=trixie; packages=(lammps); expect='lammps_20250204*' ;;
  2026) suite=sid; packages=(lammps); expect='lammps_20260704*' ;;
  *) echo "fetch-sources.sh: unknown release '$release' (expected 2021, 2025 or 2026)" >&2; exit 2 ;;
esac

# The Debian archive URI from the system's sources (deb822 .sources or one-line .list files):
# the first one whose path ends in /debian (not -security, -updates or a third-party archive).
debian_uri() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] && awk '/^URIs:/ { for (i = 2; i <= NF; i++) print $i }' "$f"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -f "$f" ] && awk '$1 == "deb" || $1 == "deb-src" { for (i = 2; i <= NF; i++) if ($i ~ /^[a-z]+:\/\//) { print $i; break } }' "$f"
  done
}
uri=$(debian_uri | grep -E '/debian/?$' | head -n 1 || true)
if [ -z "$uri" ]; then
  echo "fetch-sources.sh: no Debian archive (a URI ending in /debian) in /etc/apt/sources*; " \
       "give one with DEBIAN_ARCHIVE_URI=..." >&2
  uri=${DEBIAN_ARCHIVE_URI:?}
fi
uri=${DEBIAN_ARCHIVE_URI:-$uri}

apt_dir="$dest/apt-$suite"
apt_opts=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$apt_dir"
          -o Dir::State::Lists="$apt_dir/lists" -o Dir::Cache="$apt_dir/cache"
          -o APT::Sandbox::User=root)
updated=0
for spec in "${packages[@]}"; do
  name=${spec%%=*}
  [ -f "$dest/$name.done" ] && continue
  if [ $updated -eq 0 ]; then
    mkdir -p "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial"
    cat > "$apt_dir/src.sources" <<SRC
Types: deb-src
URIs: $uri
Suites: $suite
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    apt-get "${apt_opts[@]}" update -qq
    updated=1
  fi
  rm -rf "$dest/$name.dl"; mkdir -p "$dest/$name.dl"
  if ! (cd "$dest/$name.dl" && apt-get "${apt_opts[@]}" source --download-only "$spec" >"$dest/$name.log" 2>&1); then
    if ! ls "$dest/$name.dl"/*.orig.tar.* >/dev/null 2>&1; then
      cat "$dest/$name.log" >&2
      echo "fetch-sources.sh: could not download $spec from $uri ($suite)" >&2
      exit 1
    fi
  fi
  echo "$spec" > "$dest/$name.done"
done
if ! ls "$dest"/lammps.dl/$expect.orig.tar.* >/dev/null 2>&1; then
  echo "fetch-sources.sh: $suite now serves $(ls "$dest"/lammps.dl/*.orig.tar.* 2>/dev/null), not $expect" >&2
  rm -f "$dest/lammps.done"
  exit 1
fi
