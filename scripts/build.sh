#!/usr/bin/env bash
# Configures and builds copvk into build/ (Release). Extra arguments go to cmake's configure step.
# A unity build (eight sources per compiler run) about halves a clean build on two cores: most
# of a source's compile time is parsing and instantiating Eigen and JSON, once per batch instead
# of once per file. For quick rebuilds of one file pass -DCMAKE_UNITY_BUILD=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON "$@"
cmake --build build -j "$(nproc)"
