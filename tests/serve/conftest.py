"""Fixtures of the `hquad serve` tests: a real server on a free port (the
built binary, `--port 0`, the URL read from its first stdout line) and a
small HTTP client on http.client, which sends paths exactly as given (so
traversal attempts reach the server unnormalised)."""

import glob
import http.client
import json
import os
import pathlib
import signal
import subprocess
import time
import urllib.parse

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("HQUAD_BUILD_DIR", REPO / "build"))
SAMPLE = REPO / "data" / "sample.obj"
SAMPLE_CONSTRAINTS = REPO / "data" / "sample_constraints.json"


class Server:
    """One `hquad serve` process and requests to it."""

    def __init__(self, *args, cwd=None):
        exe = BUILD / "hquad"
        assert exe.exists(), f"{exe} is not built (set HQUAD_BUILD_DIR)"
        self.proc = subprocess.Popen(
            [str(exe), "serve", "--port", "0", "-q", *map(str, args)],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd)
        self.url = self.proc.stdout.readline().strip()
        if not self.url:
            err = self.proc.stderr.read()
            self.proc.wait(10)
            raise RuntimeError(f"hquad serve printed no URL: {err}")
        parsed = urllib.parse.urlparse(self.url)
        self.host, self.port = parsed.hostname, parsed.port

    def temp_dirs(self):
        """The server's own temporary folders (named after its pid)."""
        tmp = os.environ.get("TMPDIR", "/tmp")
        return glob.glob(os.path.join(tmp, f"hquad-serve-{self.proc.pid}-*"))

    def request(self, method, path, body=None, headers=None, timeout=60):
        """(status, headers dict with lower-case names, body bytes)."""
        conn = http.client.HTTPConnection(self.host, self.port, timeout=timeout)
        try:
            if isinstance(body, (dict, list)):
                body = json.dumps(body).encode()
                headers = {"Content-Type": "application/json", **(headers or {})}
            elif isinstance(body, str):
                body = body.encode()
            conn.request(method, path, body=body, headers=headers or {})
            r = conn.getresponse()
            data = r.read()
            return r.status, {k.lower(): v for k, v in r.getheaders()}, data
        finally:
            conn.close()

    def json(self, method, path, body=None, expect=200):
        status, headers, data = self.request(method, path, body)
        assert status == expect, f"{method} {path}: {status} {data[:500]!r}"
        assert headers.get("content-type", "").startswith("application/json"), headers
        return json.loads(data)

    def error(self, method, path, body=None, headers=None):
        """(status, message) of a request that must fail with a JSON error."""
        status, h, data = self.request(method, path, body, headers)
        assert status >= 400, f"{method} {path} answered {status}"
        assert h.get("content-type", "").startswith("application/json"), (status, h, data[:200])
        return status, json.loads(data)["error"]

    def upload(self, path, name=None):
        name = name or pathlib.Path(path).name
        return self.json("POST", "/api/mesh?name=" + urllib.parse.quote(name),
                         pathlib.Path(path).read_bytes())

    def wait_job(self, job, timeout=60):
        end = time.time() + timeout
        while time.time() < end:
            s = self.json("GET", f"/api/remesh/{job}")
            if s["state"] not in ("queued", "running"):
                return s
            time.sleep(0.05)
        raise AssertionError(f"job {job} still running after {timeout} s")

    def stop(self, sig=signal.SIGTERM, timeout=20):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise
        self.proc.stdout.close()
        self.proc.stderr.close()
        return self.proc.returncode


@pytest.fixture(scope="module")
def server():
    """A server without a mesh and without a page (--web-dir not given, the
    test build may have none: the tests of the page's files make their own)."""
    s = Server()
    yield s
    s.stop()


@pytest.fixture(scope="module")
def loaded(server):
    """The sample mesh uploaded to `server`: its MESHINFO."""
    return server.upload(SAMPLE)
