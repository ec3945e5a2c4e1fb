#!/usr/bin/env bash
# The README's test command: installs, builds and runs every test, C++ and Python, through CTest;
# then builds a second tree with AddressSanitizer + UndefinedBehaviorSanitizer and runs the C++
# tests there too. SS_SKIP_SANITIZERS=1 skips the second stage (for a quick local run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900

if [ "${SS_SKIP_SANITIZERS:-0}" != "1" ]; then
  echo "== second build: AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)"
  # -g1 instead of RelWithDebInfo's -g (line tables are enough for ASan's stack traces; -O2 kept,
  # so -Werror sees the same warnings as before): measured 2026-12-13 on this 2-core box, ASan
  # compiles of calib's calibrate.cpp take 19.6 s CPU instead of 29.6 s and make_style's CLI11
  # parser 39.8 s instead of 47.9 s, objects 2.2-2.4x smaller (faster links). -O1 -g1 would halve
  # the compile CPU (12.8 s, 23.9 s) but was not verified warning-free over the whole tree. Every
  # test still runs here; benchmarks, Python and the fuzzers (SS_FUZZ) are not built, the fuzz
  # replay tests are.
  BUILD_DIR=build-asan bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSS_SANITIZE=ON \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DSS_BUILD_PYTHON=OFF -DSS_BUILD_BENCHMARKS=OFF
  # Mesa's llvmpipe keeps JIT state until exit; its allocations are not ours to report.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export LSAN_OPTIONS="suppressions=$(pwd)/scripts/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 1800 -LE no_sanitizer
fi
