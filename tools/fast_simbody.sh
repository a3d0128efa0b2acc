#!/usr/bin/env bash
# tools/fast_simbody.sh [--prefix DIR] [--jobs N]
#
# Builds Debian's own Simbody 3.7 source (the libsimbody-dev package's, with
# Debian's patches) in Release, which adds -DNDEBUG -O2, into a prefix: by
# default ${XDG_CACHE_HOME:-~/.cache}/cddr/simbody-3.7-release. Debian's binary
# package is built without NDEBUG, which keeps Simbody's debug checks in
# every state access (issue 15). Then configure cddr against it:
#
#   cmake -S . -B build-fast -DCMAKE_BUILD_TYPE=Release -DCDDR_SIMBODY_PREFIX=<prefix>
#
# The source comes through apt-get with private folders, so the machine's apt
# configuration is left as it is: a sources folder holding one deb-src entry
# for the same Debian archive, its own lists folder, `update`, then
# `source --download-only simbody`. Simbody's tests, examples and visualizer
# are not built. Prints how long each step took.
set -euo pipefail

prefix="${XDG_CACHE_HOME:-$HOME/.cache}/cddr/simbody-3.7-release"
jobs="$(nproc)"
while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) prefix="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fast_simbody.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done

for tool in apt-get dpkg-source cmake; do
  command -v "$tool" >/dev/null || { echo "fast_simbody.sh: '$tool' is missing" >&2; exit 2; }
done
if [ -f "$prefix/.cddr-simbody-release" ]; then
  echo "fast_simbody.sh: a Release Simbody is already in $prefix (remove the folder to rebuild)"
  exit 0
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/cddr-simbody.XXXXXX")"
trap 'rm -rf "$work"' EXIT
started=$(date +%s)
step() { echo "fast_simbody.sh: $1 ($(( $(date +%s) - started )) s so far)"; }

# The archive and keyring of the machine's own Debian sources (deb entries).
mkdir -p "$work/sources" "$work/lists/partial" "$work/src"
cat > "$work/sources/debian-src.sources" <<EOF
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
apt_private=(-o Dir::Etc::sourcelist=/dev/null -o "Dir::Etc::sourceparts=$work/sources"
             -o "Dir::State::Lists=$work/lists" -o APT::Sandbox::User=root)
step "fetching the source list"
apt-get -q "${apt_private[@]}" update >/dev/null
step "downloading Debian's simbody source"
(cd "$work/src" && apt-get -q "${apt_private[@]}" source --download-only simbody >/dev/null)
dsc="$(ls "$work"/src/simbody_*.dsc | head -n1)"
(cd "$work/src" && dpkg-source --no-check -x "$dsc" simbody >/dev/null)

step "configuring (Release, no tests, examples or visualizer)"
cmake -S "$work/src/simbody" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF \
  -DBUILD_VISUALIZER=OFF -DSIMBODY_VISUALIZER_INSTALL_DIR=libexec/simbody \
  -DBUILD_TESTS_AND_EXAMPLES_STATIC=OFF \
  -DBUILD_TESTS_AND_EXAMPLES_SHARED=OFF -DINSTALL_DOCS=OFF >/dev/null
step "building with $jobs jobs"
build_start=$(date +%s)
cmake --build "$work/build" -j"$jobs" >/dev/null
step "installing into $prefix"
cmake --install "$work/build" >/dev/null
# The marker cddr's CMake option reads: this prefix holds a Simbody built
# with NDEBUG (its own configure also checks the installed headers' flags).
echo "CMAKE_BUILD_TYPE=Release" > "$prefix/.cddr-simbody-release"
echo "fast_simbody.sh: done in $(( $(date +%s) - started )) s (build $(( $(date +%s) - build_start )) s): $prefix"
