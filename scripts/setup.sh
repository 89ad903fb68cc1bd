#!/usr/bin/env bash
# Installs the Debian packages the project needs, only when some are missing.
# Fast no-op when everything is present. Run as root (or with sudo available).
# xvfb: Blender's undo needs a window, so the undo test runs Blender on a
# virtual display. clang and libclang-rt-14-dev (libFuzzer and the sanitizer
# runtimes of Debian 12's clang 14): scripts/fuzz.sh. ninja-build: the
# sanitizer and fuzz builds (it keeps both cores busy).
set -euo pipefail

PACKAGES=(
  blender python3-numpy python3.11-dev
  cmake g++ pybind11-dev libeigen3-dev libopenmesh-dev nlohmann-json3-dev
  libstb-dev libgtest-dev libbenchmark-dev
  xvfb xauth
  clang libclang-rt-14-dev ninja-build
)

missing=()
for p in "${PACKAGES[@]}"; do
  # dpkg -s also answers for removed-but-configured packages: require "install ok installed".
  status=$(dpkg -s "$p" 2>/dev/null || true)
  if [[ "$status" != *$'\nStatus: install ok installed'* ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "setup: missing packages (${missing[*]}) and not root and no sudo: install them as root" >&2
    exit 1
  fi
fi
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}" </dev/null
echo "setup: done"
