#!/usr/bin/python3
"""The studio's HTTP API against what it promises (apps/ss_studio/README.md, "Security"):

    http_test.py SS_STUDIO SOURCE_DIR

No request path reaches outside the page's folder (encoded '..' forms included), no name in a
request becomes a path outside the working folder, two sessions do not see each other's state,
uploads are capped and decoded with the apps' refusals, bad requests get a 4xx with a one-line
reason and the server keeps running, sessions are capped and expire, and the working folder is
removed on exit.
"""
import json
import math
import os
import socket
import struct
import sys
import time
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from studio_server import Studio, wait_for  # noqa: E402

passed = failed = 0


def check(ok, what):
    global passed, failed
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    passed, failed = passed + bool(ok), failed + (not ok)


def one_line_4xx(status, body, want=None):
    text = body.decode("utf-8", "replace")
    ok = 400 <= status < 500 and text.endswith("\n") and "\n" not in text[:-1] and len(text) > 5
    return ok and (want is None or status == want)


def raw_get(port, target):
    """A request line sent as typed, so that no client library normalises the path."""
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        s.sendall(f"GET {target} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n".encode())
        data = b""
        while chunk := s.recv(65536):
            data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    return int(head.split()[1]), body


def png(width, height, pixel):
    """An RGB PNG of pixel(x, y) -> (r, g, b), written with zlib alone."""
    rows = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


TWO_SPHERES = [(100, 105), (300, 105)]  # centres; radius 60, a 3 px ink ring inside it


def two_spheres(x, y):
    """Two outlined spheres on paper; the right one has a cast shadow outside its rim from 210 to
    330 degrees (counter-clockwise from the right, y up: under it)."""
    for i, (cx, cy) in enumerate(TWO_SPHERES):
        d = math.hypot(x - cx, y - cy) - 60
        angle = math.degrees(math.atan2(-(y - cy), x - cx)) % 360
        if d < -3:
            return (150, 150, 150)
        if d < 0:
            return (30, 30, 36)
        if i == 1 and d < 28 and 210 < angle < 330:
            return (60, 60, 90)
    grain = (x * 7 + y * 13) % 5
    return (240 - grain, 236 - grain, 228 - grain)


def main():
    exe, source = sys.argv[1], os.path.abspath(sys.argv[2])
    drawing = open(os.path.join(source, "data", "drawings", "abredvik_pencil.png"), "rb").read()
    with Studio(exe, "--drawing-mib", "2", "--mesh-mib", "1", "--sessions", "3", "--idle-minutes", "0.05") as s:
        # Paths: only the page's own files.
        status, _ = raw_get(s.port, "/index.html")
        check(status == 200, "the page is served")
        secret = b"cmake_minimum_required"  # the top-level CMakeLists.txt, above the page's folder
        for target in ["/../../../../CMakeLists.txt", "/%2e%2e/%2e%2e/%2e%2e/%2e%2e/CMakeLists.txt",
                       "/..%2f..%2f..%2f..%2fCMakeLists.txt", "/%252e%252e/%252e%252e/CMakeLists.txt",
                       "/js/../../../../../CMakeLists.txt", "/js/%2E%2E/%2E%2E/%2E%2E/%2E%2E/%2E%2E/CMakeLists.txt",
                       "/..\\..\\..\\..\\CMakeLists.txt", "/%c0%ae%c0%ae/%c0%ae%c0%ae/CMakeLists.txt",
                       "//etc/passwd", "/../../../../../../etc/passwd", "/index.html%00.png", "/.%2e/.%2e/etc/passwd",
                       "/api/../../../../etc/passwd", "/js/"]:
            status, body = raw_get(s.port, target)
            check(400 <= status < 500 and secret not in body and b"root:" not in body, f"GET {target} -> {status}")

        a, b = s.session(), s.session()
        # Names in requests are looked up, never joined into paths.
        for path, want in [(f"/api/sessions/{a}/style?name=../../../../etc/passwd", 404),
                           (f"/api/sessions/{a}/style?name=%2e%2e%2fstyles%2fpencil_hatching", 404),
                           (f"/api/sessions/{a}/mesh?name=../meshes/bunny.obj", 404),
                           (f"/api/sessions/{a}/mesh?ext=../../x", 415),
                           (f"/api/sessions/{a}/compare/..%2f..%2fx", 404),
                           ("/api/sessions/../../etc/passwd", 404),
                           ("/api/sessions/%2e%2e%2f%2e%2e/style?name=x", 404)]:
            status, _, body = s.request("POST", path, body=b"x")
            check(one_line_4xx(status, body, want), f"POST {path} -> {status} {body.strip()[:70]!r}")

        # Two sessions: A's drawing is not B's.
        status, _, body = s.request("POST", f"/api/sessions/{a}/drawing", body=drawing)
        check(status == 200 and json.loads(body)["found"], "session A calibrates its drawing")
        state_b = json.loads(s.request("GET", f"/api/sessions/{b}")[2])
        check(state_b["drawing"] is None and state_b["style"] == "pencil_hatching", "session B still has the bundled style")
        check(s.request("GET", f"/api/sessions/{b}/overlay.png")[0] == 404, "B has no overlay of A's drawing")
        png_a = s.request("POST", f"/api/sessions/{a}/render?purpose=preview", body={})[2]
        png_b = s.request("POST", f"/api/sessions/{b}/render?purpose=preview", body={})[2]
        check(png_a != png_b and png_b.startswith(b"\x89PNG"), "A and B render in their own styles")
        status, _, body = s.request("POST", f"/api/sessions/{a}/ellipse", body={"cx": 250, "cy": 250, "a": 150, "b": 140, "angle_deg": 0})
        check(status == 200 and json.loads(body)["corrected"], "A corrects its ellipse")
        check(json.loads(s.request("GET", f"/api/sessions/{b}")[2])["drawing"] is None, "B is untouched by A's correction")
        check(s.request("GET", f"/api/sessions/{a[:-1]}0/")[0] == 404, "a guessed id finds nothing")

        # A corrected ellipse reads what lies around its own rim: dragged from one sphere to the
        # other, the atlas the band reads (the exported one) has the other's surroundings.
        c = s.session()
        status, _, body = s.request("POST", f"/api/sessions/{c}/drawing", body=png(400, 220, two_spheres))
        check(status == 200 and not json.loads(body)["found"], "two equal spheres: the calibrator asks for a hand")
        for (cx, cy), shadow in zip(TWO_SPHERES, [set(), set(range(42, 66))]):
            status, _, body = s.request("POST", f"/api/sessions/{c}/ellipse",
                                        body={"cx": cx, "cy": cy, "a": 58.5, "b": 58.5, "angle_deg": 0})
            exported = json.loads(s.request("GET", f"/api/sessions/{c}/export/atlas.json")[2])
            kinds = exported.get("surroundings", {}).get("kind", [])
            read = {i for i, k in enumerate(kinds) if k == "shadow"}
            outline = sum(k == "outline" for k in kinds)
            check(status == 200 and len(kinds) == 72 and read == shadow and outline == 72 - len(shadow)
                  and exported["surroundings_found"]["paper_window"] and "paper_sample" in exported,
                  f"corrected onto the sphere at ({cx}, {cy}): {len(read)} shadow sectors "
                  f"({min(read, default=0) * 5}-{(max(read, default=-1) + 1) * 5} deg), {outline} outline")
        status, _, paper = s.request("GET", f"/api/sessions/{c}/export/atlas_paper.png")
        check(status == 200 and paper.startswith(b"\x89PNG"), "the atlas's paper sample is exported beside it")
        check(s.request("POST", f"/api/sessions/{c}/close")[0] == 204, "its session closes (the cap below counts A and B)")

        # Bad requests: a 4xx with a one-line reason each.
        big = b"\x89PNG\r\n\x1a\n" + b"\0" * (3 << 20)
        cases = [("POST", f"/api/sessions/{a}/render", b"{not json", 400),
                 ("POST", f"/api/sessions/{a}/render", b"[" * 50 + b"]" * 50, 400),
                 ("POST", f"/api/sessions/{a}/render", b'{"synth": {"windw": 3}}', 400),
                 ("POST", f"/api/sessions/{a}/render", b'{"synth": {"window": 4}}', 400),
                 ("POST", f"/api/sessions/{a}/render", b'{"synth": {"search": "magic"}}', 400),
                 ("POST", f"/api/sessions/{a}/render", b'{"camera": {"width": 5000}}', 400),
                 ("POST", f"/api/sessions/{a}/render", b'{"camera": {"width": 1e300}}', 400),
                 ("POST", f"/api/sessions/{a}/render", b'{"lens": {}}', 400),
                 ("POST", f"/api/sessions/{a}/render?purpose=print", b"{}", 400),
                 ("POST", f"/api/sessions/{a}/drawing", b"not an image at all", 400),
                 ("POST", f"/api/sessions/{a}/drawing", drawing[: len(drawing) // 2], 400),
                 ("POST", f"/api/sessions/{a}/drawing", big, 413),
                 ("POST", f"/api/sessions/{a}/ellipse", b'{"cx": 1}', 400),
                 ("POST", f"/api/sessions/{a}/ellipse", b'{"cx": 1e9, "cy": 0, "a": 10, "b": 10, "angle_deg": 0}', 400),
                 ("POST", f"/api/sessions/{a}/mesh?ext=obj", b"v 0 0 0\nf 1 2 3\n", 400),
                 ("POST", f"/api/sessions/{a}/mesh?ext=stl", b"solid x\nendsolid x\n", 400),
                 ("POST", f"/api/sessions/{a}/mesh?ext=glb", b"glTF" + b"\xff" * 64, 400),
                 ("POST", f"/api/sessions/{a}/export/turntable?frames=0", b"", 400),
                 ("POST", f"/api/sessions/{a}/export/turntable?frames=100000", b"", 400),
                 ("POST", f"/api/sessions/{a}/export/turntable?frames=4x", b"", 400),
                 ("POST", f"/api/sessions/{a}/export/turntable?degrees=nan", b"", 400),
                 ("POST", f"/api/sessions/{a}/export/turntable?fps=0", b"", 400),
                 ("POST", f"/api/sessions/{a}/export/turntable?frames=2", b'{"synth": {"search": "full-flann"}}', 400),
                 ("POST", f"/api/sessions/{a}/export/turntable?frames=2", b'{"camera": {"width": 5000}}', 400),
                 ("GET", "/api/nothing", None, 404),
                 ("DELETE", "/api/info", None, 404)]
        for method, path, body, want in cases:
            status, _, reply = s.request(method, path, body=body)
            ok = one_line_4xx(status, reply, want) if want < 500 else status == want
            check(ok, f"{method} {path.replace(a, 'A')} {(body or b'')[:24]!r} -> {status} {reply.strip()[:80]!r}")
        status, headers, mp4 = s.request("POST", f"/api/sessions/{a}/export/turntable?frames=3&degrees=30",
                                         body=b'{"camera": {"width": 96, "height": 80}}')
        check(status == 200 and headers.get("Content-Type") == "video/mp4" and mp4[4:8] == b"ftyp"
              and headers.get("X-Frames") == "3" and "_turntable.mp4" in headers.get("Content-Disposition", ""),
              f"a turntable export is an MP4 ({status}, {len(mp4)} bytes, {headers.get('X-Frames')} frames)")
        check(not [n for n in os.listdir(os.path.join(s.work, a)) if n.endswith(".mp4")], "the exported MP4 is not left in the session's folder")
        status, _, body = s.request("GET", "/api/info", headers={"Host": "evil.example:80"})
        check(one_line_4xx(status, body, 403), "a foreign Host header (DNS rebinding) is refused")
        status, _, body = s.request("POST", "/api/sessions", body=b"", headers={"Origin": "http://evil.example"})
        check(one_line_4xx(status, body, 403), "a cross-site POST is refused")
        status, _, body = s.request("POST", f"/api/sessions/{a}/mesh?ext=obj", body=b"mtllib ../../../../etc/passwd\n" + open(os.path.join(source, "data", "meshes", "bunny.obj"), "rb").read()[:1 << 20])
        check(status in (200, 413), f"an OBJ naming a material file elsewhere loads without reading it -> {status}")

        # Sessions are capped, and expire.
        s.session()
        status, _, body = s.request("POST", "/api/sessions", body=b"")
        check(status == 503 and b"sessions" in body, f"a fourth session over --sessions 3 -> {status}")
        check(s.request("GET", "/api/info")[0] == 200 and s.alive(), "the server is still up after every refusal")
        wait_for(lambda: not os.path.exists(os.path.join(s.work, b)), 30, "B's folder to go")  # asking would keep it alive
        check(s.request("GET", f"/api/sessions/{b}")[0] == 404, "an idle session expires, its folder gone (--idle-minutes 0.05)")
    check(s.exit_code == 5 and not os.path.exists(s.work), f"SIGTERM: exit code {s.exit_code}, working folder removed")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
