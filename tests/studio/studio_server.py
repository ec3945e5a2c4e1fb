"""Starts ss_studio on a free loopback port for a test and stops it: `with Studio(exe) as s: s.url`.

The server is asked for port 0 and prints the port it bound; it is stopped with SIGTERM (exit code
5, the working folder removed) and killed if it has not stopped within 20 s.
"""
import http.client
import json
import os
import re
import signal
import subprocess
import tempfile
import time


class Studio:
    def __init__(self, exe, *flags, work=None):
        self.exe, self.flags = exe, list(flags)
        self.work = work or os.path.join(tempfile.mkdtemp(prefix="studio_test_"), "work")
        self.proc = None
        self.url = self.port = None
        self.exit_code = None

    def __enter__(self):
        self.proc = subprocess.Popen([self.exe, "--port", "0", "--host", "127.0.0.1", "--work", self.work, *self.flags],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        if not m:
            self.proc.kill()
            raise RuntimeError(f"ss_studio did not print its URL: {line!r} {self.proc.stderr.read()!r}")
        self.port = int(m.group(1))
        self.url = m.group(0)
        return self

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.exit_code = self.proc.returncode if self.proc else None
        return self.exit_code

    def __exit__(self, *exc):
        self.stop()

    def alive(self):
        return self.proc.poll() is None

    def rss_mib(self):
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
        return 0.0

    def connection(self, timeout=60):
        return http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)

    def request(self, method, path, body=None, headers=None, conn=None):
        """(status, headers dict, body bytes); a fresh connection unless one is given."""
        own = conn is None
        conn = conn or self.connection()
        try:
            if isinstance(body, (dict, list)):
                body = json.dumps(body)
            conn.request(method, path, body=body, headers=headers or {})
            r = conn.getresponse()
            return r.status, dict(r.getheaders()), r.read()
        finally:
            if own:
                conn.close()

    def session(self, conn=None):
        status, _, body = self.request("POST", "/api/sessions", body=b"", conn=conn)
        assert status == 201, (status, body)
        return json.loads(body)["id"]


def flags_for(info, settings):
    """analogy_render's flags for the page's settings, from the fields' own flag names."""
    flags = []
    for section, fields in info["sections"].items():
        for f in fields:
            value = settings[section][f["name"]]
            if f["type"] == "bool":
                value = "on" if value in (True, "on") else "off"
            flags.append(f"{f['flag']}={value}")
    return flags


def wait_for(predicate, timeout, what):
    end = time.time() + timeout
    while time.time() < end:
        v = predicate()
        if v:
            return v
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")
