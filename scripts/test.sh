#!/usr/bin/env bash
# The README's test command: installs, builds and runs every test, C++ and Python, through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
