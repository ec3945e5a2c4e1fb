#!/usr/bin/python3
"""Where a build's CPU goes: a compiler and linker launcher that records each command's CPU time.

Wall times are no guide on a shared machine; user+sys CPU of the command and its children is.
  cmake ... -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/scripts/compile_cpu.py \\
            -DCMAKE_C_COMPILER_LAUNCHER=$PWD/scripts/compile_cpu.py \\
            -DCMAKE_CXX_LINKER_LAUNCHER=$PWD/scripts/compile_cpu.py
  SS_CPU_LOG=cpu.log CCACHE_DISABLE=1 ninja -C build-measure -j2
  scripts/compile_cpu.py --summary cpu.log      # totals by kind and folder, the heaviest commands
Each line of the log: CPU seconds, wall seconds, the command's output file.
"""
import collections
import os
import sys
import time


def run(args):
    start = time.time()
    pid = os.fork()
    if pid == 0:
        try:
            os.execvp(args[0], args)
        except OSError as error:
            print(f"compile_cpu.py: cannot run {args[0]}: {error.strerror}", file=sys.stderr)
        os._exit(127)
    _, status, usage = os.wait4(pid, 0)
    output = args[args.index("-o") + 1] if "-o" in args[:-1] else "?"
    with open(os.environ.get("SS_CPU_LOG", "compile_cpu.log"), "a") as log:
        log.write(f"{usage.ru_utime + usage.ru_stime:.2f}\t{time.time() - start:.2f}\t{output}\n")
    return os.waitstatus_to_exitcode(status)


def summary(path, top=25):
    rows = []
    with open(path) as log:
        for line in log:
            cpu, _, output = line.rstrip("\n").split("\t")
            rows.append((float(cpu), output))
    by_kind = collections.Counter()
    by_folder = collections.Counter()
    for cpu, output in rows:
        kind = "compile" if output.endswith((".o", ".gch")) else "link/archive"
        by_kind[kind] += cpu
        by_folder[output.split("/CMakeFiles/")[0] if "/CMakeFiles/" in output else "."] += cpu
    total = sum(cpu for cpu, _ in rows)
    print(f"{len(rows)} commands, {total:.0f} s CPU")
    for name, counter in (("kind", by_kind), ("folder", by_folder)):
        for key, cpu in counter.most_common():
            print(f"  {name:6} {key:40} {cpu:8.1f} s  {100 * cpu / (total or 1):5.1f} %")
    for cpu, output in sorted(rows, reverse=True)[:top]:
        print(f"  {cpu:7.2f} s  {output}")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--summary":
        summary(sys.argv[2])
    elif len(sys.argv) > 1:
        sys.exit(run(sys.argv[1:]))
    else:
        sys.exit("compile_cpu.py: give a command to run, or --summary LOG")
