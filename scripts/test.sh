#!/usr/bin/env bash
# Installs what is missing, builds hquad with its tests, and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DHQUAD_BUILD_TESTS=ON
ctest --test-dir build --output-on-failure -j"$(nproc)"
