#!/usr/bin/python3
"""The studio's orbiting latency, driven through its HTTP API as the page drives it:

    bench/studio_latency.py BUILD [--requests 100] [--mesh bunny.obj]

Starts ss_studio on a free loopback port, opens one session, and sends preview requests one after
another (the page keeps one in flight), the camera turning 3 degrees and rising 1 a request, after
5 unmeasured ones. For each preview setting it prints the round trip's median and p95 as the client
measures them, and the server's own medians for the G-buffer, the synthesis and the PNG.
"""
import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "studio"))
from studio_server import Studio  # noqa: E402
import time  # noqa: E402

SETTINGS = [
    ("default (what the studio previews with)", {}),
    ("paper preset", {"synth": {"search": "targeted", "window": 5}}),
    ("default, threads 2", {"synth": {"threads": 2}}),
]


def percentile(values, q):
    values = sorted(values)
    return values[int(q * (len(values) - 1))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--requests", type=int, default=100)
    ap.add_argument("--mesh", default="bunny.obj")
    args = ap.parse_args()
    exe = os.path.join(args.build, "apps", "ss_studio", "ss_studio")
    with Studio(exe) as s:
        conn = s.connection()
        sid = s.session(conn)
        s.request("POST", f"/api/sessions/{sid}/mesh?name={args.mesh}", body=b"", conn=conn)
        print(f"| 400x400 preview, {args.mesh}, {args.requests} requests | median ms | p95 ms | G-buffer | synthesis | PNG |")
        print("|---|---|---|---|---|---|")
        for name, extra in SETTINGS:
            rows = []
            for k in range(args.requests + 5):
                body = {"camera": {"azimuth": 3 * k, "elevation": (k % 60) - 30}, **extra}
                t = time.perf_counter()
                status, headers, _ = s.request("POST", f"/api/sessions/{sid}/render?purpose=preview", body=body, conn=conn)
                ms = 1000 * (time.perf_counter() - t)
                if status != 200:
                    sys.exit(f"request failed: {status}")
                if k >= 5:
                    rows.append((ms, float(headers["X-Render-Ms"]), float(headers["X-Synthesis-Ms"]), float(headers["X-Encode-Ms"])))
            total = [r[0] for r in rows]
            med = [statistics.median(r[i] for r in rows) for i in range(1, 4)]
            print(f"| {name} | {statistics.median(total):.1f} | {percentile(total, 0.95):.1f} | "
                  f"{med[0]:.1f} | {med[1]:.1f} | {med[2]:.1f} |")
        conn.close()


if __name__ == "__main__":
    main()
