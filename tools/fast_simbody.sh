#!/usr/bin/env bash
# tools/fast_simbody.sh [--prefix DIR] [--jobs N] [--no-profile]
#
# Builds Debian's own Simbody 3.7 source (the libsimbody-dev package's, with
# Debian's patches) for speed and installs it into a prefix, by default
# ${XDG_CACHE_HOME:-~/.cache}/cddr/simbody-3.7-release. Debian's binary package
# is built without NDEBUG, which keeps Simbody's debug checks in every state
# access. Then configure cddr against it:
#
#   cmake -S . -B build-fast -DCMAKE_BUILD_TYPE=Release -DCDDR_SIMBODY_PREFIX=<prefix>
#
# The build: Simbody's own Release flags (-DNDEBUG -O2), plus link-time
# optimization and -fno-semantic-interposition (calls inside each Simbody
# library may then be inlined rather than go through the PLT), and a
# profile-guided second pass: a first, instrumented Simbody runs cddr's own
# program (built from this checkout against it, in a temporary folder) on
# shipped scenarios, and the second build uses that profile (so run it after
# ./setup.sh, which installs the packages that program needs). --no-profile
# stops after one build without the profile (255 s here against 711 s; the
# 1 kHz paper run 1.2x slower).
# No -march=native: the library stays runnable on every x86-64 node of a
# cluster.
#
# The source comes through apt-get with private folders, so the machine's apt
# configuration is left as it is: a sources folder holding one deb-src entry
# for the same Debian archive, its own lists folder, `update`, then
# `source --download-only simbody`. Simbody's tests, examples and visualizer
# are not built. Prints how long each step took.
set -euo pipefail

prefix="${XDG_CACHE_HOME:-$HOME/.cache}/cddr/simbody-3.7-release"
jobs="$(nproc)"
profile=1
while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) prefix="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --no-profile) profile=0; shift ;;
    -h|--help) sed -n '2,28p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fast_simbody.sh: unknown argument '$1' (try --help)" >&2; exit 2 ;;
  esac
done

for tool in apt-get dpkg-source cmake; do
  command -v "$tool" >/dev/null || { echo "fast_simbody.sh: '$tool' is missing" >&2; exit 2; }
done
# What the marker file says about the build (the plain Release builds of
# earlier versions of this script wrote only the first line).
flavour="FLAVOUR=lto"
[ "$profile" = 0 ] || flavour="FLAVOUR=lto+profile"
if [ -f "$prefix/.cddr-simbody-release" ]; then
  if grep -qx "$flavour" "$prefix/.cddr-simbody-release"; then
    echo "fast_simbody.sh: a Release Simbody ($flavour) is already in $prefix (remove the folder to rebuild)"
  else
    echo "fast_simbody.sh: $prefix holds a Simbody built otherwise ($(grep -s '^FLAVOUR=' "$prefix/.cddr-simbody-release" || echo 'plain Release, no LTO or profile')); remove the folder to rebuild it with $flavour"
  fi
  exit 0
fi
repo="$(cd "$(dirname "$0")/.." && pwd)"

work="$(mktemp -d "${TMPDIR:-/tmp}/cddr-simbody.XXXXXX")"
trap 'rm -rf "$work"' EXIT
started=$(date +%s)
step() { echo "fast_simbody.sh: $1 ($(( $(date +%s) - started )) s so far)"; }

# The archive and keyring of the machine's own Debian sources (deb entries).
mkdir -p "$work/sources" "$work/lists/partial" "$work/src"
cat > "$work/sources/debian-src.sources" <<SOURCES
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
apt_private=(-o Dir::Etc::sourcelist=/dev/null -o "Dir::Etc::sourceparts=$work/sources"
             -o "Dir::State::Lists=$work/lists" -o APT::Sandbox::User=root)
step "fetching the source list"
apt-get -q "${apt_private[@]}" update >/dev/null
step "downloading Debian's simbody source"
(cd "$work/src" && apt-get -q "${apt_private[@]}" source --download-only simbody >/dev/null)
dsc="$(ls "$work"/src/simbody_*.dsc | head -n1)"
(cd "$work/src" && dpkg-source --no-check -x "$dsc" simbody >/dev/null)

# Simbody's CMake forces CMAKE_CXX_FLAGS_RELEASE to its own "-DNDEBUG -O2";
# the extra flags go into CMAKE_CXX_FLAGS, which it keeps. Both passes of the
# profile-guided build must use the same flags, or gcc finds that the
# profile does not match the code (-Werror=coverage-mismatch).
speed="-flto=auto -fno-semantic-interposition"
# build_simbody INSTALL_PREFIX EXTRA_FLAGS: configure, build and install.
build_simbody() {
  cmake -S "$work/src/simbody" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS="$speed $2" -DCMAKE_C_FLAGS="$speed $2" \
    -DCMAKE_SHARED_LINKER_FLAGS="$speed $2" \
    -DCMAKE_INSTALL_PREFIX="$1" -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF \
    -DBUILD_VISUALIZER=OFF -DSIMBODY_VISUALIZER_INSTALL_DIR=libexec/simbody \
    -DBUILD_TESTS_AND_EXAMPLES_STATIC=OFF \
    -DBUILD_TESTS_AND_EXAMPLES_SHARED=OFF -DINSTALL_DOCS=OFF >/dev/null
  cmake --build "$work/build" -j"$jobs" >/dev/null
  cmake --install "$work/build" >/dev/null
  # The marker that says this prefix holds a Simbody built with NDEBUG
  # (cddr's configure also checks the library itself).
  printf 'CMAKE_BUILD_TYPE=Release\n%s\n' "$flavour" > "$1/.cddr-simbody-release"
}

build_start=$(date +%s)
if [ "$profile" = 1 ]; then
  step "building an instrumented Simbody with $jobs jobs"
  build_simbody "$work/instrumented" "-fprofile-generate -fprofile-update=single"
  step "building the cddr program against it"
  cmake -S "$repo" -B "$work/cddr" -DCMAKE_BUILD_TYPE=Release -DCDDR_SIMBODY_PREFIX="$work/instrumented" \
    -DCDDR_BUILD_TESTS=OFF -DCDDR_BUILD_BENCHMARKS=OFF -DCDDR_BUILD_EXAMPLES=OFF >/dev/null
  cmake --build "$work/cddr" -j"$jobs" --target cddr >/dev/null
  step "running shipped scenarios for the profile"
  # The paper's cases at 1 kHz and continuous, with both allocators; a rigid
  # 8-cable platform; elastic cables under gravity.
  train() { "$work/cddr/cddr" run "$repo/scenarios/$1" --no-render -q -o "$work/runs" "${@:2}" >/dev/null; }
  for cables in three four; do
    for rate in 1000 0; do
      train "paper/${cables}_cable_feedforward.yaml" --set allocator.method=exact --set controller.rate_hz=$rate
    done
  done
  train paper/three_cable_feedforward.yaml --set allocator.method=ipopt
  train platform/eight_cables.yaml
  train beyond/elastic_cables.yaml
  step "building Simbody again with the profile"
  build_simbody "$prefix" "-fprofile-use -fprofile-partial-training -Wno-missing-profile"
else
  step "building with $jobs jobs (no profile)"
  build_simbody "$prefix" ""
fi
echo "fast_simbody.sh: done in $(( $(date +%s) - started )) s (builds $(( $(date +%s) - build_start )) s): $prefix"
