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
  # -g1 instead of RelWithDebInfo's -g: line tables are enough for ASan's stack traces, and the
  # compiles and links are much lighter (docs/results.md, build times); -O2 kept, so -Werror sees
  # the warnings the Release build sees. Every test still runs here; benchmarks, Python and the
  # fuzzers (SS_FUZZ) are not built, the fuzz replay tests are.
  BUILD_DIR=build-asan bash scripts/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSS_SANITIZE=ON \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DSS_BUILD_PYTHON=OFF -DSS_BUILD_BENCHMARKS=OFF
  # Mesa's llvmpipe keeps JIT state until exit; its allocations are not ours to report.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export LSAN_OPTIONS="suppressions=$(pwd)/scripts/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 1800 -LE no_sanitizer
fi
