#!/usr/bin/env bash
# Installs skinbot's build and test dependencies from Debian 12's packages.
#   scripts/install_deps.sh          what `make`, `make test`, `make demo` need
#   scripts/install_deps.sh --fuzz   and clang + libFuzzer for `make fuzz` (tests/fuzz)
# Idempotent: packages already present are skipped. When not root (and no sudo),
# prints the exact apt-get line to run and exits 1.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  coinor-libipopt-dev
  libsuitesparse-dev libopenblas0-pthread libopenblas-pthread-dev
  libosmesa6-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libhpdf-dev fonts-dejavu-core
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev libkainjow-mustache-dev nlohmann-json3-dev
  libmujoco-dev libqhull-dev libexpat1-dev
  liburdfdom-tools python3-jsonschema
  libbullet-dev
  ffmpeg poppler-utils qpdf
  gcc-avr avr-libc binutils-avr arduino-core-avr
)
for arg in "$@"; do
  case "$arg" in
    --fuzz) PACKAGES+=(clang libfuzzer-14-dev) ;;
    *) echo "install_deps: unknown option '$arg' (expected --fuzz)" >&2; exit 2 ;;
  esac
done

# One dpkg-query for the whole list (one call per package took 3.5 s when all are present).
declare -A installed=()
while read -r name status; do
  [ "$status" = "install ok installed" ] && installed[${name%%:*}]=1
done < <(dpkg-query -W -f='${Package} ${Status}\n' "${PACKAGES[@]}" 2>/dev/null || true)
missing=()
for p in "${PACKAGES[@]}"; do
  [ -n "${installed[$p]:-}" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

line="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    SUDO=sudo
  else
    echo "install_deps: missing packages; run as root:" >&2
    echo "  apt-get update && $line" >&2
    exit 1
  fi
else
  SUDO=
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
