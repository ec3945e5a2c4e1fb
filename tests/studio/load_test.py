#!/usr/bin/python3
"""Holds N sessions orbiting at once against one studio on loopback and reports what it saw:

    load_test.py SS_STUDIO [--sessions 8] [--seconds 60] [--max-rss-mib 2048]

Each session opens its own connection and asks for previews (the page's orbiting request, 400 px)
one after another, turning 5 degrees a request, for the given time; the loop is bounded by time and
by a request count. Fails on any failed request, on a server RSS over --max-rss-mib, or on an RSS
in the last third of the run more than 64 MiB over the most the first two thirds reached (growth).
Prints the request count, throughput, latency median and p95, and the RSS samples' start, peak and end.
"""
import argparse
import json
import os
import statistics
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from studio_server import Studio  # noqa: E402

MAX_REQUESTS_PER_SESSION = 100000


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("studio")
    ap.add_argument("--sessions", type=int, default=8)
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--max-rss-mib", type=float, default=2048)
    args = ap.parse_args()

    latencies, failures, lock = [], [], threading.Lock()
    with Studio(args.studio, "--sessions", str(args.sessions)) as s:
        end = time.time() + args.seconds

        def orbit(index):
            conn = s.connection(timeout=120)
            try:
                sid = s.session(conn)
                for k in range(MAX_REQUESTS_PER_SESSION):
                    if time.time() > end:
                        break
                    body = {"camera": {"azimuth": (index * 45 + 5 * k) % 360, "elevation": 15}}
                    t = time.perf_counter()
                    status, _, png = s.request("POST", f"/api/sessions/{sid}/render?purpose=preview", body=body, conn=conn)
                    ms = 1000 * (time.perf_counter() - t)
                    with lock:
                        if status != 200 or not png.startswith(b"\x89PNG"):
                            failures.append((status, png[:100]))
                        else:
                            latencies.append(ms)
                s.request("DELETE", f"/api/sessions/{sid}", conn=conn)
            except Exception as e:  # a dropped connection is a failed request
                with lock:
                    failures.append(("exception", repr(e)))
            finally:
                conn.close()

        rss = []
        threads = [threading.Thread(target=orbit, args=(i,)) for i in range(args.sessions)]
        t0 = time.time()
        for t in threads:
            t.start()
        while any(t.is_alive() for t in threads):
            rss.append((time.time() - t0, s.rss_mib()))
            time.sleep(0.5)
        for t in threads:
            t.join()
        elapsed = time.time() - t0
        alive = s.alive()

    third = [r for t, r in rss if t <= 2 * elapsed / 3] or [0.0]
    last = [r for t, r in rss if t > 2 * elapsed / 3] or [0.0]
    latencies.sort()
    p95 = latencies[int(0.95 * (len(latencies) - 1))] if latencies else float("nan")
    report = {"sessions": args.sessions, "seconds": round(elapsed, 1), "requests": len(latencies), "failed": len(failures),
              "per_second": round(len(latencies) / elapsed, 1),
              "median_ms": round(statistics.median(latencies), 1) if latencies else None, "p95_ms": round(p95, 1),
              "rss_mib": {"first": round(rss[0][1], 1) if rss else None, "peak": round(max(r for _, r in rss), 1) if rss else None,
                          "end": round(rss[-1][1], 1) if rss else None}}
    print(json.dumps(report))
    problems = []
    if failures:
        problems.append(f"{len(failures)} failed requests, first {failures[0]}")
    if not latencies:
        problems.append("no request succeeded")
    if not alive:
        problems.append("the server died")
    if max(r for _, r in rss) > args.max_rss_mib:
        problems.append(f"RSS peaked over {args.max_rss_mib} MiB")
    if max(last) > max(third) + 64:
        problems.append(f"RSS grew in the last third: {max(last):.0f} MiB over {max(third):.0f} MiB before")
    for p in problems:
        print("FAIL " + p)
    print(f"{0 if problems else 1} passed, {1 if problems else 0} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
