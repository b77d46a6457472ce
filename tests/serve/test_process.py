"""`hquad serve` as a process: its help, the page's files (and nothing
outside their folder), its temporary folder, removed on SIGTERM and SIGINT,
and a clean exit."""

import os
import pathlib
import shutil
import signal
import subprocess

import pytest

from conftest import BUILD, SAMPLE, SAMPLE_CONSTRAINTS, Server


def test_help_names_every_option():
    out = subprocess.run([str(BUILD / "hquad"), "serve", "--help"], capture_output=True, text=True, check=True).stdout
    for opt in ("--port", "--host", "--open", "--max-upload-mb", "--web-dir", "--weld", "--strict", "--quiet"):
        assert opt in out, opt
    top = subprocess.run([str(BUILD / "hquad"), "--help"], capture_output=True, text=True, check=True).stdout
    assert "serve" in top


def test_bad_options_fail_before_listening(tmp_path):
    exe = str(BUILD / "hquad")
    r = subprocess.run([exe, "serve", "--port", "70000"], capture_output=True, text=True)
    assert r.returncode == 1 and "70000" in r.stderr
    r = subprocess.run([exe, "serve", "--port", "0", "--web-dir", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 3 and "index.html" in r.stderr
    r = subprocess.run([exe, "serve", "--port", "0", str(tmp_path / "missing.obj")], capture_output=True, text=True)
    assert r.returncode == 2 and "missing.obj" in r.stderr


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_stops_cleanly_and_removes_the_temporary_folder(sig):
    s = Server(SAMPLE)
    dirs = s.temp_dirs()
    assert len(dirs) == 1 and oct(os.stat(dirs[0]).st_mode & 0o777) == "0o700"
    # The upload is kept there, nowhere else.
    assert [p.name for p in pathlib.Path(dirs[0]).iterdir()] == ["mesh-m1.obj"]
    # A remesh running while the signal comes is cancelled, not waited for.
    cons = SAMPLE_CONSTRAINTS.read_text()
    s.json("POST", "/api/remesh", f'{{"mesh": "m1", "constraints": {cons}, "options": {{"target_vertices": 20000}}}}',
           expect=202)
    assert s.stop(sig, timeout=10) == 0
    assert not os.path.exists(dirs[0])


def test_the_page_is_served_and_nothing_outside_its_folder(tmp_path):
    web = tmp_path / "web"
    web.mkdir()
    (web / "index.html").write_text("<!doctype html><title>hquad</title>")
    (web / "app.js").write_text("console.log('hquad');")
    (web / "sub").mkdir()
    (web / "sub" / "x.css").write_text("body{}")
    (tmp_path / "secret.txt").write_text("do not serve")
    os.symlink(tmp_path / "secret.txt", web / "link.txt")
    s = Server("--web-dir", web)
    try:
        status, h, body = s.request("GET", "/")
        assert status == 200 and h["content-type"].startswith("text/html") and b"hquad" in body
        status, h, body = s.request("GET", "/app.js")
        assert status == 200 and "javascript" in h["content-type"]
        status, h, body = s.request("GET", "/sub/x.css")
        assert status == 200 and h["content-type"].startswith("text/css")
        for path in ("/../secret.txt", "/%2e%2e/secret.txt", "/sub/..%2f..%2fsecret.txt", "/%2E%2E%2Fsecret.txt",
                     "/sub/%2e%2e/%2e%2e/secret.txt", "/..%5csecret.txt", "/link.txt", "//etc/passwd",
                     "/%00index.html"):
            status, h, body = s.request("GET", path)
            assert status in (400, 404), (path, status)
            assert b"do not serve" not in body and b"root:" not in body, path
            assert h["content-type"].startswith("application/json"), path
        status, h, body = s.request("GET", "/missing.js")
        assert status == 404
    finally:
        s.stop()


def test_no_page_built_says_how_to_build_it(tmp_path):
    # A copy of the binary in a folder without web/ next to it.
    bindir = BUILD / f"serve-test-{os.getpid()}"
    bindir.mkdir(exist_ok=True)
    try:
        exe = bindir / "hquad"
        shutil.copy2(BUILD / "hquad", exe)
        proc = subprocess.Popen([str(exe), "serve", "--port", "0", "-q"], stdout=subprocess.PIPE, text=True)
        url = proc.stdout.readline().strip()
        import http.client
        import json
        import urllib.parse
        u = urllib.parse.urlparse(url)
        conn = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
        conn.request("GET", "/")
        r = conn.getresponse()
        msg = json.loads(r.read())["error"]
        assert r.status == 404 and "npm" in msg
        conn.request("GET", "/api/state")
        r = conn.getresponse()
        assert r.status == 200 and json.loads(r.read())["mesh"] is None
        conn.close()
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(10) == 0
        proc.stdout.close()
    finally:
        shutil.rmtree(bindir)
