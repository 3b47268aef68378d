#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (as root, or a user with sudo for the apt step),
# builds SUNDIALS from Debian's source package, the project's four FMUs (pam.fmu,
# pam3.fmu, muscle.fmu and controller.fmu, each with its linux64 and win64 binaries and
# its sources) and the core library libpamcore, and runs the main job: fmpy simulate
# with pam.fmu's defaults, to out/default.csv and out/default.png.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo

missing=()
need() { command -v "$1" >/dev/null || missing+=("${@:2}"); }
need gcc build-essential
need make make
need cmake cmake
need dpkg-source dpkg-dev
need xz xz-utils
python3 -c 'import ensurepip, venv' 2>/dev/null || missing+=(python3-venv)
# clang and its libFuzzer runtime, for the fuzzing test (fuzz/run.sh)
{ command -v clang >/dev/null &&
  compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null; } ||
  missing+=(clang libclang-rt-14-dev)
need clang-format clang-format
# win64: the mingw-w64 cross compiler, and wine to run the win64 tests
need x86_64-w64-mingw32-gcc gcc-mingw-w64-x86-64-win32
need wine wine
[ -x /usr/lib/wine/wine64 ] || missing+=(wine64)
if [ ${#missing[@]} -gt 0 ]; then
  echo "== apt: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

bash scripts/sundials.sh linux64
bash scripts/sundials.sh win64
# CVODES for the benchmark's forward sensitivities (bench/sensitivities.c) only
bash scripts/sundials.sh cvodes

if [ ! -x .venv/bin/python ]; then
  echo "== Python: creating .venv"
  python3 -m venv .venv
fi
echo "== Python: installing the pam package and its tools"
.venv/bin/python -m pip install -q --disable-pip-version-check -e "python[test]"

echo "== Build: pam.fmu, pam3.fmu, muscle.fmu, controller.fmu (linux64 + win64 + sources), libpamcore"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" >/dev/null
echo "   build/pam.fmu, build/pam3.fmu, build/muscle.fmu, build/controller.fmu, build/libpamcore.so"

echo "== Main job: fmpy simulate build/pam.fmu (defaults)"
mkdir -p out
.venv/bin/fmpy simulate build/pam.fmu --output-variables pS p2 F2 --output-file out/default.csv
.venv/bin/python -m pam.studies.csvplot out/default.csv out/default.png
echo "   out/default.csv, out/default.png"
