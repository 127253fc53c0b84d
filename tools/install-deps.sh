#!/usr/bin/env bash
# Installs terramarch's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped by apt, and apt-get update
# runs only when a package is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libglfw3-dev libglm-dev libopenimageio-dev openimageio-tools libopenexr-dev libgdal-dev
  libosmesa6-dev libegl-dev libegl1-mesa-dev libgl-dev libgles-dev mesa-common-dev
  libgl1-mesa-dri libegl-mesa0
  python3 python3-glad python3-jinja2
  nlohmann-json3-dev libgtest-dev libgmock-dev
  libimgui-dev libstb-dev xvfb xauth
  gnuplot-nox parallel ffmpeg help2man slurm-wlm munge
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done" >&2
