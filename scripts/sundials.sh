#!/usr/bin/env bash
# SUNDIALS for pam.fmu, from Debian's own source package: fetched without touching the
# machine's apt configuration, checked against deps/SHA256SUMS, unpacked with Debian's
# patches applied, and built as CVODE alone (static, PIC, double, 64-bit indices,
# optimised for the generic target: the FMU has to run on other machines too).
# CVODES, the same integrator with forward sensitivities, gets a prefix of its own for
# the benchmark's comparison with the fit's finite differences (bench/sensitivities.c):
# no FMU and no library of the project links it.
#
#   scripts/sundials.sh source            unpack into build/deps/sundials-src
#   scripts/sundials.sh linux64|win64     build and install into build/deps/sundials-PLATFORM
#   scripts/sundials.sh cvodes            CVODES for linux64 into build/deps/sundials-cvodes-linux64
#
# Why not libsundials-dev: Debian compiles it at -O0 (its rules pass
# -DCMAKE_C_FLAGS=-fcommon, which replaces the -O2 of dpkg-buildflags), about 3x slower,
# and it has no Windows build.
set -euo pipefail
cd "$(dirname "$0")/.."

VERSION=6.4.1+dfsg1-3
REPO=$PWD
DEPS=$REPO/build/deps
SRC=$DEPS/sundials-src
KEYRING=/usr/share/keyrings/debian-archive-keyring.gpg

fetch_source() {
  [ -f "$SRC/.unpacked-$VERSION" ] && return
  local work=$DEPS/sundials-apt
  rm -rf "$work" "$SRC"
  mkdir -p "$work/lists/partial" "$work/cache/archives/partial" "$work/download"
  echo "deb-src [signed-by=$KEYRING] http://deb.debian.org/debian bookworm main" \
    >"$work/sources.list"
  # the signed index vouches for the files, deps/SHA256SUMS pins them; a private
  # sources list, index and cache leave the machine's apt state as it was, index and cache: the machine's apt state is left as it was
  local apt=(-o Dir::Etc::SourceList="$work/sources.list" -o Dir::Etc::SourceParts=-
             -o Dir::State::Lists="$work/lists" -o Dir::Cache="$work/cache"
             -o APT::Sandbox::User=root -qq)
  echo "== SUNDIALS: fetching Debian's source package sundials $VERSION"
  apt-get "${apt[@]}" update
  (cd "$work/download" && apt-get "${apt[@]}" source --download-only "sundials=$VERSION")
  (cd "$work/download" && sha256sum --quiet -c "$REPO/deps/SHA256SUMS") || {
    echo "SUNDIALS: the downloaded files do not match deps/SHA256SUMS" >&2; exit 1; }
  dpkg-source --no-check -x "$work/download/sundials_$VERSION.dsc" "$SRC" >/dev/null
  touch "$SRC/.unpacked-$VERSION"
  rm -rf "$work"
}

# Runs a command with its output in $log (SUNDIALS' own warnings are not ours to fix),
# showing the end of it if the command fails.
logged() {
  "$@" >>"$log" 2>&1 || { tail -n 40 "$log" >&2; echo "failed: $*, see $log" >&2; exit 1; }
}

# build_platform PLATFORM [cvodes]: CVODE, or CVODES, for PLATFORM into its prefix.
build_platform() {
  local platform=$1 module=${2:-cvode} toolchain=()
  local tag=$platform
  [ "$module" = cvodes ] && tag=cvodes-$platform
  local prefix=$DEPS/sundials-$tag
  [ -f "$prefix/.built-$VERSION" ] && return
  case $platform in
    linux64) ;;
    win64) toolchain=(-DCMAKE_TOOLCHAIN_FILE="$REPO/cmake/mingw-w64-x86_64.cmake") ;;
    *) echo "usage: scripts/sundials.sh source|linux64|win64|cvodes" >&2; exit 2 ;;
  esac
  local cvode=ON cvodes=OFF
  [ "$module" = cvodes ] && cvode=OFF cvodes=ON
  fetch_source
  echo "== SUNDIALS: building ${module^^} for $platform into $prefix"
  local build=$DEPS/sundials-build-$tag
  rm -rf "$build" "$prefix"
  log=$DEPS/sundials-$tag.log
  : >"$log"
  logged cmake -S "$SRC" -B "$build" "${toolchain[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib \
    -DBUILD_CVODE=$cvode -DBUILD_ARKODE=OFF -DBUILD_CVODES=$cvodes -DBUILD_IDA=OFF \
    -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON \
    -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DSUNDIALS_PRECISION=double \
    -DSUNDIALS_INDEX_SIZE=64 -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF \
    -DENABLE_LAPACK=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DEXAMPLES_ENABLE_C=OFF \
    -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF
  logged cmake --build "$build" -j "$(nproc)"
  logged cmake --install "$build"
  rm -rf "$build"
  touch "$prefix/.built-$VERSION"
}

case ${1:-} in
  source) fetch_source ;;
  cvodes) build_platform linux64 cvodes ;;
  *) build_platform "${1:-}" ;;
esac
