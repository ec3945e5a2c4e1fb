#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each for a bounded
# time (FUZZ_SECONDS, default 60). Crashes land in fuzz/regressions/<target>/ for the replay test.
# Usage: bash scripts/fuzz.sh [target ...]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
SECONDS_EACH=${FUZZ_SECONDS:-60}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DSS_FUZZ=ON -DSS_BUILD_TESTS=OFF -DSS_BUILD_BENCHMARKS=OFF \
  -DSS_BUILD_PYTHON=OFF -DSS_WERROR=OFF > build-fuzz.configure.log
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=($(cd fuzz/targets && ls *.cpp | sed 's/\.cpp$//'))
cmake --build build-fuzz -j"$(nproc)" --target fuzz_make_seeds $(printf 'fuzz_%s ' "${targets[@]}")
./build-fuzz/fuzz/fuzz_make_seeds build-fuzz/corpus
# OpenMesh leaks 16 bytes per mostream connect (a library bug, scripts/lsan.supp): not a finding.
export LSAN_OPTIONS="suppressions=$(pwd)/scripts/lsan.supp:print_suppressions=0"
printf '%-24s %12s %8s\n' target executions crashes
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "fuzz/regressions/$t"
  log="build-fuzz/fuzz_$t.log"
  dict=()
  [ -f "build-fuzz/corpus/$t.dict" ] && dict=(-dict="build-fuzz/corpus/$t.dict")
  ./build-fuzz/fuzz/fuzz_"$t" "${dict[@]}" -max_total_time="$SECONDS_EACH" -max_len=65536 -rss_limit_mb=4096 \
    -timeout=10 -artifact_prefix="fuzz/regressions/$t/" -print_final_stats=1 \
    "build-fuzz/corpus/$t" "fuzz/regressions/$t" > "$log" 2>&1 || true
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  crashes=$(ls "fuzz/regressions/$t" | grep -cE '^(crash|leak|timeout|oom)-' || true)
  printf '%-24s %12s %8s\n' "$t" "$runs" "$crashes"
done
