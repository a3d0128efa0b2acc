#!/usr/bin/env bash
# Installs the Debian 12 packages cddr needs, only those that are missing.
# Sourced by setup.sh and test.sh.
set -euo pipefail

CDDR_PACKAGES=(
  build-essential cmake pkg-config
  libsimbody-dev libeigen3-dev coinor-libipopt-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  libfreetype-dev fonts-dejavu-core libpng-dev gnuplot-nox
  libgoogle-perftools-dev
)

# A one-node Slurm cluster for the tests of `cddr sweep --backend slurm`
# (tools/slurm_cluster.sh). Optional: if these cannot be installed the
# build goes on and those tests are skipped; CDDR_WITH_SLURM=0 leaves them out.
# Their services are not started by the packages here (no systemd), and the
# cluster script starts its own daemons.
CDDR_SLURM_PACKAGES=(munge slurmctld slurmd slurm-client)

cddr_missing_packages() {
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

cddr_install_missing() {
  local missing=() slurm_missing=()
  mapfile -t missing < <(cddr_missing_packages "${CDDR_PACKAGES[@]}")
  if [ "${CDDR_WITH_SLURM:-1}" != 0 ]; then
    mapfile -t slurm_missing < <(cddr_missing_packages "${CDDR_SLURM_PACKAGES[@]}")
  fi
  if [ ${#missing[@]} -eq 0 ] && [ ${#slurm_missing[@]} -eq 0 ]; then
    return 0
  fi
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  if [ ${#missing[@]} -ne 0 ]; then
    echo "cddr: installing missing Debian packages: ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
  if [ ${#slurm_missing[@]} -ne 0 ]; then
    echo "cddr: installing Slurm for the Slurm backend's tests: ${slurm_missing[*]}"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${slurm_missing[@]}" ||
      echo "cddr: warning: Slurm could not be installed; the Slurm backend's tests will be skipped" >&2
  fi
}

cddr_build() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j"$(nproc)"
}
