#!/usr/bin/env bash
# Installs the Debian packages hquad needs; does nothing when they are there.
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libeigen3-dev libsuitesparse-dev libopenblas-dev libmetis-dev
  libtbb-dev nlohmann-json3-dev libcli11-dev libtinygltf-dev
  libcpp-httplib-dev libssl-dev zlib1g-dev libbrotli-dev
  libgtest-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The viewer's page is built with node and npm (web/); the browser test drives
# Debian's chromium. A node installed otherwise (with its own npm) is kept:
# Debian's npm package would conflict with it.
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
