#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite (ctest; every test runs with
# the Khronos validation layer). Tests reading ../shared/data carry the ctest label "data".
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)"
