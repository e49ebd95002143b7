# Shared helpers for the scripts in this folder. Source it, do not run it.
# shellcheck shell=bash

set -euo pipefail

CDEM_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CDEM_CACHE=${CONCRETE_DEM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/concrete-dem}

# The pinned LAMMPS release (Debian's source package of the release after bookworm).
LAMMPS_VERSION=20250204
LAMMPS_DEB_VERSION=20250204+dfsg.1-2
LAMMPS_DEB_SUITE=trixie
LAMMPS_ORIG_TARBALL=lammps_20250204+dfsg.1.orig.tar.xz
LAMMPS_ORIG_SHA256=3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7

CDEM_STEP="start"

step() {
  CDEM_STEP="$*"
  printf '\n==> %s\n' "$*"
}

on_error() {
  local rc=$?
  printf '\nFAILED (exit %s) during step: %s\n' "$rc" "$CDEM_STEP" >&2
  exit "$rc"
}
trap on_error ERR

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

# Debian packages the build and the tests use (libgmock-dev and libyaml-dev: LAMMPS's
# force-style test harness, tests/force-styles).
CDEM_DEBS=(g++ cmake ninja-build ccache xz-utils pkg-config
  openmpi-bin libopenmpi-dev libgtest-dev libgmock-dev libyaml-dev
  python3 python3-numpy python3-matplotlib python3-pytest python3-scipy python3-pyfftw
  python3-vtk9 clang-format)

ensure_debs() {
  local missing=()
  local p
  for p in "${CDEM_DEBS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "all Debian packages present"
    return 0
  fi
  echo "installing missing Debian packages: ${missing[*]}"
  as_root apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Prints the path of the unpacked LAMMPS source tree for the pinned version,
# fetching it with apt's source mechanism if the cache does not have it.
lammps_source_dir() {
  echo "$CDEM_CACHE/lammps-$LAMMPS_VERSION"
}

# Runs mpirun the way this machine needs it (root, more ranks than cores).
cdem_mpirun() {
  local extra=()
  [ "$(id -u)" -eq 0 ] && extra+=(--allow-run-as-root)
  mpirun "${extra[@]}" --oversubscribe "$@"
}
