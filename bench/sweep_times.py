#!/usr/bin/python3
"""synth_bench's coherent sweep, before and after binaries interleaved, as a table of medians.

For each program given (--bench NAME=PATH; several are run in turn, round by round, so that a
before and an after share the machine's load), each round runs --filter with --repetitions
repetitions and keeps every repetition's counters (not google-benchmark's aggregates). The table
gives, per program and benchmark, the median and the minimum of `synth+sil_ms` (the synthesis and
silhouette stages' wall time), of `synthesis_ms`, of `silhouette_ms` and of the call's process CPU time (every thread
of the process: the sweep's, and the set-up's row bands), over rounds x repetitions. The load average
is printed before and after: the machine is shared.

  /usr/bin/python3 bench/sweep_times.py --bench before=/tmp/synth_bench_main \\
      --bench after=build/modules/synth/synth_bench --rounds 6 --repetitions 4
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
from markdown import print_table  # bench/markdown.py, beside this script


def run(path, flt, repetitions):
    out = subprocess.run([path, f"--benchmark_filter={flt}", f"--benchmark_repetitions={repetitions}",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    rows = []
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        rows.append((b["run_name"], b["synth+sil_ms"], b["synthesis_ms"], b["silhouette_ms"], b["cpu_time"]))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", action="append", required=True, help="NAME=PATH of a synth_bench")
    ap.add_argument("--filter", default="BM_Coherent/size:800/threads:(1|0)/")
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--repetitions", type=int, default=4)
    a = ap.parse_args()
    benches = [b.split("=", 1) for b in a.bench]
    for name, path in benches:
        if not os.access(path, os.X_OK):
            sys.exit(f"sweep_times: --bench {name}: '{path}' is not an executable")
    print(f"load before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    times = {}  # (program, benchmark) -> ([synth+sil], [synthesis], [silhouette], [process CPU])
    for _ in range(a.rounds):
        for name, path in benches:
            for bench, *values in run(path, a.filter, a.repetitions):
                for column, v in zip(times.setdefault((name, bench), ([], [], [], [])), values):
                    column.append(v)
    print(f"load after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    rows = []
    for (name, bench), columns in sorted(times.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        cells = [f"{f(c):.{2 if c is columns[2] else 1}f}" for c in columns for f in (statistics.median, min)]
        rows.append([bench.replace("/process_time/real_time", ""), name, *cells, str(len(columns[0]))])
    print_table(["benchmark", "program", "synth+sil median ms", "min", "synthesis median ms", "min",
                 "silhouette median ms", "min", "process CPU median ms", "min", "runs"], rows)


if __name__ == "__main__":
    main()
