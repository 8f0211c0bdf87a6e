#!/usr/bin/env bash
# Install, with apt-get, the Debian packages wvbi needs that are missing.
# Idempotent and non-interactive: does nothing when everything is present.
#   scripts/install-deps.sh          install what is missing
#   scripts/install-deps.sh --list   print the package list, one per line
# apt-get runs with --no-install-recommends, as on a bare machine, so every
# package whose files the build, the tests or the demo use is listed here (or
# is a hard Depends of one listed). tests/deps/check_closure.py checks it.
set -euo pipefail

PACKAGES=(
  # compilers and build tools; libc6-dev is only a Recommends of gcc
  gcc g++ libc6-dev make cmake pkg-config
  # numerics
  libfftw3-dev libopenblas-dev liblapacke-dev
  # files and tests
  libcsv-dev libcyaml-dev libyaml-dev libcmocka-dev
  # SUMO: libsumocpp/libtracicpp, sumo and netconvert come with 'sumo'; its XML
  # schemas (/usr/share/sumo/data/xsd, used to validate networks and routes)
  # and its Python tools are in 'sumo-tools', only a Recommends of 'sumo'
  sumo sumo-tools
  # sweeps across processes; plots
  libopenmpi-dev openmpi-bin gnuplot-nox
  # CalculiX (ccx): the bridge's finite-element model and its import tests
  calculix-ccx
  # the fuzz harnesses (tests/fuzz): clang with libFuzzer and the sanitizers'
  # runtime, which is only a Recommends of clang
  clang libclang-rt-14-dev
  # the format check and make format (tests/structure/check_format.sh)
  clang-format-14
  # the tests' scripts and the Python layer (Debian's own python3 and numpy,
  # not whatever is first on PATH); pytest for its tests
  python3 python3-numpy python3-pytest mawk time
  # the locale definitions (de_DE, UTF-8) from which the locale tests make a
  # decimal-comma locale with localedef (libc-bin)
  locales
)

if [ "${1:-}" = "--list" ]; then
  printf '%s\n' "${PACKAGES[@]}"
  exit 0
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps: not root and no sudo; install as root: apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
