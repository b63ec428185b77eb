#!/bin/sh
# Extracts real meshes (made by others, shipped with CGAL's demos) for the test suite:
#   elephant.off fandisk.off bunny00.off cube-shuffled.off elephant-with-holes.off
#   tet-shuffled.off cube4-shuffled.off oblong-shuffled.off blobby-shuffled.off
#   anchor.off couplingdown.off joint.off spool.off mushroom.off (open) cube_quad.off torus_quad.off
# from Debian's libcgal-demo package into the directory $1 (default: build/test-data).
#
# Source: /usr/share/doc/libcgal-demo/data.tar.gz (members data/meshes/NAME). When that file is
# missing (e.g. a Docker image that drops /usr/share/doc), the package is fetched with
# `apt-get download libcgal-demo` into a temporary directory and data.tar.gz is taken out of the
# .deb with `dpkg-deb --fsys-tarfile`. CGAL_DEMO_DATA_TARBALL overrides the first path (tests).
#
# Idempotent (does nothing when every file is present), quiet on success, safe to run
# concurrently (files are moved into place atomically). Exits non-zero with a message when the
# files cannot be obtained.
set -eu

dest=${1:-build/test-data}
names="elephant.off fandisk.off bunny00.off cube-shuffled.off elephant-with-holes.off
  tet-shuffled.off cube4-shuffled.off oblong-shuffled.off blobby-shuffled.off
  anchor.off couplingdown.off joint.off spool.off mushroom.off cube_quad.off torus_quad.off"
member_dir=data/meshes
doc_tarball=${CGAL_DEMO_DATA_TARBALL:-/usr/share/doc/libcgal-demo/data.tar.gz}  # override for testing

die() {
  echo "fetch_test_data.sh: $*" >&2
  exit 1
}

missing=""
for n in $names; do
  [ -s "$dest/$n" ] || missing="$missing $n"
done
[ -n "$missing" ] || exit 0

mkdir -p "$dest" || die "cannot create $dest"
work=$(mktemp -d "$dest/.fetch.XXXXXX") || die "cannot create a temporary directory in $dest"
trap 'rm -rf "$work"' EXIT INT TERM

tarball=$doc_tarball
if [ ! -r "$tarball" ]; then
  command -v apt-get >/dev/null 2>&1 || die "$doc_tarball is missing and apt-get is not available"
  command -v dpkg-deb >/dev/null 2>&1 || die "$doc_tarball is missing and dpkg-deb is not available"
  (cd "$work" && apt-get download libcgal-demo >/dev/null 2>&1) ||
    die "$doc_tarball is missing and 'apt-get download libcgal-demo' failed (try apt-get update)"
  deb=$(ls "$work"/libcgal-demo_*.deb 2>/dev/null | head -n 1)
  [ -n "$deb" ] || die "apt-get download produced no libcgal-demo .deb"
  mkdir "$work/deb"
  # The package keeps the tarball in its doc directory (libcgal-dev's in 5.5.1-2, reached through
  # a symlink /usr/share/doc/libcgal-demo when installed).
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$work/deb" --wildcards './usr/share/doc/*/data.tar.gz' 2>/dev/null ||
    die "the libcgal-demo package has no usr/share/doc/*/data.tar.gz"
  tarball=$(ls "$work"/deb/usr/share/doc/*/data.tar.gz 2>/dev/null | head -n 1)
  [ -n "$tarball" ] || die "the libcgal-demo package has no usr/share/doc/*/data.tar.gz"
fi

members=""
for n in $missing; do
  members="$members $member_dir/$n"
done
mkdir "$work/x"
# shellcheck disable=SC2086  # word splitting of $members is intended
tar -xzf "$tarball" -C "$work/x" $members 2>/dev/null ||
  die "cannot extract$members from $tarball"

for n in $missing; do
  [ -s "$work/x/$member_dir/$n" ] || die "$n is missing or empty in $tarball"
  mv -f "$work/x/$member_dir/$n" "$dest/$n" || die "cannot move $n into $dest"
done
exit 0
