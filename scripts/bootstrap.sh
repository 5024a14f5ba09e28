#!/usr/bin/env bash
# Installs Osprey's build dependencies on a Debian 12 machine, once per machine.
#
#  * Debian packages: compilers, CMake, Open MPI, parallel HDF5, Eigen, toml++,
#    CLI11, nlohmann-json, GoogleTest, and Debian's python3 with numpy/matplotlib
#    for the plotting scripts.
#  * Kokkos (OpenMP + Serial): Debian ships Kokkos only inside Trilinos 13.2
#    (Serial only, broken CMake config), so we build the Kokkos 3.4.1 copy
#    contained in Debian's own trilinos *source* package into a cached prefix
#    (Osprey uses no Kokkos Kernels routine: docs/gpu.md says why). Skipped when Kokkos_ROOT names an
#    existing installation (clusters bring Kokkos 4.x with CUDA/HIP, e.g. Spack).
#
# Idempotent: every step checks whether its result is already there.
# Prints the Kokkos prefix on the last line of stdout.
#
# Usage: scripts/bootstrap.sh [--debug]
#   --debug  build Kokkos in Debug mode with bounds checks (prefix kokkos-3.4.1-debug),
#            used by the `debug` CMake preset.
set -euo pipefail

PREFIX=${OSPREY_DEPS:-$HOME/.cache/osprey-deps}
VARIANT=""
BUILD_TYPE=Release
EXTRA_KOKKOS=()
if [[ ${1:-} == --debug ]]; then
  VARIANT=-debug
  BUILD_TYPE=Debug
  EXTRA_KOKKOS=(-DKokkos_ENABLE_DEBUG=ON -DKokkos_ENABLE_DEBUG_BOUNDS_CHECK=ON)
fi
KOKKOS_PREFIX=$PREFIX/kokkos-3.4.1$VARIANT
JOBS=${JOBS:-$(nproc)}
SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO=sudo

log() { echo "[bootstrap] $*" >&2; }

need_pkgs=(build-essential cmake git pkg-config xz-utils dpkg-dev
  libopenmpi-dev openmpi-bin libhdf5-openmpi-dev libeigen3-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libgtest-dev
  python3-numpy python3-matplotlib clang-format)
missing=()
for p in "${need_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  log "installing Debian packages: ${missing[*]}"
  $SUDO apt-get update -q >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}" >&2
fi

if [[ -n ${Kokkos_ROOT:-} ]]; then
  [[ -d $Kokkos_ROOT ]] || { log "Kokkos_ROOT=$Kokkos_ROOT does not exist"; exit 1; }
  log "using Kokkos from Kokkos_ROOT=$Kokkos_ROOT"
  echo "$Kokkos_ROOT"
  exit 0
fi

if [[ -f $KOKKOS_PREFIX/.complete ]]; then
  log "Kokkos 3.4.1$VARIANT already installed in $KOKKOS_PREFIX"
  echo "$KOKKOS_PREFIX"
  exit 0
fi

# --- fetch the trilinos source package (only its Kokkos folders are used) ---
SRC=$PREFIX/src
mkdir -p "$SRC"
if ! ls "$SRC"/trilinos_13.2.0*.orig.tar.* >/dev/null 2>&1; then
  # A deb-src entry derived from this machine's own apt sources (no host names
  # are written into the repository).
  if ! grep -rqsE '^(deb-src|Types:.*deb-src)' /etc/apt/sources.list /etc/apt/sources.list.d/; then
    log "adding deb-src entries mirrored from the machine's apt sources"
    tmp=$(mktemp)
    for f in /etc/apt/sources.list.d/*.sources; do
      [[ -f $f ]] && sed -E 's/^Types:.*/Types: deb-src/' "$f" >>"$tmp" && echo >>"$tmp"
    done
    if [[ -s $tmp ]]; then
      $SUDO cp "$tmp" /etc/apt/sources.list.d/osprey-deb-src.sources
    fi
    if [[ -f /etc/apt/sources.list ]] && grep -qE '^deb ' /etc/apt/sources.list; then
      sed -nE 's/^deb /deb-src /p' /etc/apt/sources.list >"$tmp"
      $SUDO cp "$tmp" /etc/apt/sources.list.d/osprey-deb-src.list
    fi
    rm -f "$tmp"
    $SUDO apt-get update -q >&2
  fi
  log "downloading Debian's trilinos source package (about 170 MB)"
  (cd "$SRC" && apt-get source --download-only -q trilinos >&2)
fi
tarball=$(ls "$SRC"/trilinos_13.2.0*.orig.tar.* | head -1)
if [[ ! -d $SRC/kokkos/packages/kokkos ]]; then
  log "extracting Kokkos from $(basename "$tarball")"
  rm -rf "$SRC/kokkos" && mkdir -p "$SRC/kokkos"
  tar -xf "$tarball" -C "$SRC/kokkos" --strip-components=1 --wildcards '*/packages/kokkos/*'
fi

# --- build and install ---
log "building Kokkos 3.4.1 (OpenMP + Serial, $BUILD_TYPE)"
cmake -S "$SRC/kokkos/packages/kokkos" -B "$SRC/build-kokkos$VARIANT" -DCMAKE_BUILD_TYPE=$BUILD_TYPE \
  -DCMAKE_INSTALL_PREFIX="$KOKKOS_PREFIX" -DCMAKE_CXX_STANDARD=17 \
  -DKokkos_ENABLE_OPENMP=ON -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_TESTS=OFF \
  -DBUILD_SHARED_LIBS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON "${EXTRA_KOKKOS[@]}" >&2
cmake --build "$SRC/build-kokkos$VARIANT" -j "$JOBS" >&2
cmake --install "$SRC/build-kokkos$VARIANT" >&2

touch "$KOKKOS_PREFIX/.complete"
log "installed into $KOKKOS_PREFIX"
echo "$KOKKOS_PREFIX"
