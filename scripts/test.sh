#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite (ctest; every test runs with
# the Khronos validation layer). Tests reading ../shared/data carry the ctest label "data".
# Then builds the tests again with AddressSanitizer and UndefinedBehaviorSanitizer
# (build-sanitize/) and runs them there, one ctest per test file (tests/CMakeLists.txt says why):
# leak checks on the tests that touch no Vulkan driver (the loader and drivers leak at unload,
# outside copvk), every other check on all of them. The command-line scripts and the cases
# tagged [not-sanitized] run once, in the Release build, to keep the suite within CI's 20
# minutes: generator cases that only generate more bundles of code the other generator and eval
# cases already run (noise, determinism, published timeline shapes, the re-rendered noise-free
# bundle, eval's true and moved poses), the eq. 1 search over generated timelines and the
# dense-mesh render (its cost is the host reference over 70,000 faces, code the other renderer
# cases run under the sanitizers too). The sanitizer build keeps line tables only (-g1): full
# debug information took a test file 60 s to compile under the sanitizers, line tables 35 s,
# and stack traces still name files and lines. Both builds are unity builds, as scripts/build.sh
# explains, except the test binary (tests/CMakeLists.txt). Last, the libFuzzer targets (clang,
# build-fuzz/) replay their regression cases and fuzz a short while each.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure -j "$(nproc)")

cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCOPVK_SANITIZE=ON -DCMAKE_UNITY_BUILD=ON
cmake --build build-sanitize -j "$(nproc)" --target copvk_tests
export UBSAN_OPTIONS=print_stacktrace=1
(cd build-sanitize && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j "$(nproc)")
ASAN_OPTIONS=detect_leaks=1 COPVK_VALIDATION=1 \
  build-sanitize/tests/copvk_tests "[io],[hit],[results]"

# The fuzzers (scripts/fuzz.sh, docs/fuzzing.md): every input that once was a finding, then
# each target for 20 s from the seeds; any finding fails the suite.
bash scripts/fuzz.sh --seconds 20 --parallel "$(nproc)"
