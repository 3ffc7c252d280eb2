#!/usr/bin/env bash
# Install what is missing, build, and run every test: the quick and full tiers
# in a release build and the installed tree (scripts/test-install.sh), then
# the quick tier again under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSP_WERROR=ON >/dev/null
cmake --build build -j "$jobs"
(cd build && ctest --output-on-failure -j "$jobs")
# The installed tree: example programs through pkg-config and find_package.
scripts/test-install.sh build
cmake -S . -B build-san -DCMAKE_BUILD_TYPE=Debug -DSP_SANITIZE=ON -DSP_WERROR=ON >/dev/null
cmake --build build-san -j "$jobs"
(cd build-san && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j "$jobs" -L quick)
# The fast fringe backend's portable fallback (no x86 run-time dispatch) is
# what clang builds: hold it to the reference too, where clang is installed.
if command -v clang >/dev/null 2>&1; then
  CC=clang cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Release -DSP_WERROR=ON >/dev/null
  cmake --build build-clang -j "$jobs" --target test_fringe test_fringe_fast test_fringe_frame test_fringe_kernel test_fringe_knots
  (cd build-clang && ctest --output-on-failure -R '^fringe/test_fringe(_fast|_frame|_kernel|_knots)?$')
fi
# A short smoke run of every fuzz harness (libFuzzer, clang-14, ASan + UBSan;
# scripts/fuzz.sh, docs/robustness.md "Fuzzing"), where clang-14 is installed.
# About 15 s of fuzzing after the build; fuzz.sh skips it with a message where
# clang-14 cannot build libFuzzer programs.
scripts/fuzz.sh --smoke 3
