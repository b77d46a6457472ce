"""Each bad request `hquad serve` must refuse, with its status and a JSON
message naming the problem (docs/SERVER.md, "Errors")."""

import json

import pytest

from conftest import SAMPLE, SAMPLE_CONSTRAINTS, Server


@pytest.fixture
def mesh(server):
    """The sample, uploaded anew: the current mesh of each test."""
    return server.upload(SAMPLE)


def test_no_mesh_loaded_is_409():
    s = Server()
    try:
        status, msg = s.error("GET", "/api/mesh/geometry")
        assert status == 409 and "no mesh is loaded" in msg
        status, msg = s.error("POST", "/api/field", {"mesh": "m1", "constraints": {}})
        assert status == 409
    finally:
        s.stop()


@pytest.mark.parametrize("body, want", [
    ("{not json", "malformed JSON"),
    ("", "malformed JSON"),
    ("[1, 2]", "must be a JSON object"),
    ("[" * 100000 + "]" * 100000, "nested deeper than"),
])
def test_malformed_json_is_400(server, mesh, body, want):
    status, msg = server.error("POST", "/api/field", body, {"Content-Type": "application/json"})
    assert status == 400 and want in msg, msg


def test_unknown_keys_are_400_naming_the_key(server, mesh):
    status, msg = server.error("POST", "/api/field", {"mesh": mesh["id"], "constraints": {}, "colour": 1})
    assert status == 400 and "'colour'" in msg
    status, msg = server.error("POST", "/api/remesh", {"mesh": mesh["id"], "options": {"no_such_option": 3}})
    assert status == 400 and "'no_such_option'" in msg
    status, msg = server.error("POST", "/api/field", {"mesh": mesh["id"], "constraints": {"pionts": []}})
    assert status == 400 and "pionts" in msg


@pytest.mark.parametrize("options, want", [
    ({"alpha": "lots"}, "alpha"),
    ({"tau": 7}, "tau"),
    ({"target_vertices": 2}, "target-vertices"),
    ({"target_vertices": "1000,2000"}, "one value"),
    ({"spacing": 0.1, "target_vertices": 100}, "not both"),
    ({"conforming": "yes"}, "flag"),
    ({"weights": "uniform"}, "weights"),
    ({"constraints": "/etc/passwd"}, "cannot be set here"),
    ({"field": "f.ply"}, "cannot be set here"),
])
def test_bad_remesh_options_are_400(server, mesh, options, want):
    status, msg = server.error("POST", "/api/remesh", {"mesh": mesh["id"], "options": options})
    assert status == 400 and want in msg, msg


def test_constraint_out_of_range_is_400_with_the_constraint_error(server, mesh):
    bad = {"points": [{"vertex": 99999, "value": "min"}, {"vertex": 3, "value": "max"}]}
    status, msg = server.error("POST", "/api/field", {"mesh": mesh["id"], "constraints": bad})
    assert status == 400 and "99999" in msg and "constraints" in msg, msg
    status, msg2 = server.error("POST", "/api/remesh", {"mesh": mesh["id"], "constraints": bad, "options": {}})
    assert status == 400 and "99999" in msg2
    status, msg = server.error("POST", "/api/field", {"mesh": mesh["id"], "constraints": "min at 3"})
    assert status == 400 and "JSON object" in msg


def test_stale_mesh_id_is_409(server):
    old = server.upload(SAMPLE)
    server.upload(SAMPLE)
    status, msg = server.error("POST", "/api/field", {"mesh": old["id"], "constraints": {}})
    assert status == 409 and old["id"] in msg
    status, msg = server.error("POST", "/api/constraints/auto", {"mesh": old["id"], "method": "auto"})
    assert status == 409


def test_bad_mesh_files_are_400_with_the_readers_message(server):
    status, msg = server.error("POST", "/api/mesh?name=bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    assert status == 400 and "bad.obj" in msg and "7" in msg, msg
    status, msg = server.error("POST", "/api/mesh?name=notes.txt", "hello")
    assert status == 400 and "notes.txt" in msg
    status, msg = server.error("POST", "/api/mesh", "v 0 0 0\n")
    assert status == 400 and "name=" in msg
    # A path in the name is only a name: nothing is read or written there.
    status, msg = server.error("POST", "/api/mesh?name=../../etc/passwd", "x")
    assert status == 400 and "passwd" in msg


def test_upload_over_the_limit_is_413():
    s = Server("--max-upload-mb", "0.01")
    try:
        assert s.json("GET", "/api/state")["limits"]["upload_bytes"] == int(0.01 * 1024 * 1024)
        status, msg = s.error("POST", "/api/mesh?name=big.obj", SAMPLE.read_bytes())
        assert status == 413 and "limit" in msg and "--max-upload-mb" in msg, msg
        # The server is still there.
        assert s.json("GET", "/api/state")["mesh"] is None
    finally:
        s.stop()


def test_unknown_paths_jobs_and_fields_are_404(server, mesh):
    for path in ("/api/nope", "/api/remesh/j1/colour", "/nope.html"):
        status, msg = server.error("GET", path)
        assert status == 404, (path, msg)
    status, msg = server.error("GET", "/api/remesh/j999")
    assert status == 404 and "j999" in msg
    status, msg = server.error("GET", "/api/field/f999")
    assert status == 404 and "f999" in msg


def test_wrong_method_is_405(server, mesh):
    status, msg = server.error("DELETE", "/api/state")
    assert status == 405 and "DELETE" in msg
    status, msg = server.error("POST", "/api/state", "{}")
    assert status == 405
    status, msg = server.error("POST", "/index.html", "{}")
    assert status == 405


def test_results_before_done_are_409_and_bad_format_400(server, mesh):
    cons = json.loads(SAMPLE_CONSTRAINTS.read_text())
    job = server.json("POST", "/api/remesh", {"mesh": mesh["id"], "constraints": cons,
                                              "options": {"target_vertices": 20000}}, expect=202)["job"]
    status, msg = server.error("GET", f"/api/remesh/{job}/mesh")
    assert status == 409 and job in msg
    status, msg = server.error("GET", f"/api/remesh/{job}/download?format=stl")
    assert status == 400 and "format" in msg
    # Cancelled by the next one (none here: a small one replaces it).
    small = server.json("POST", "/api/remesh", {"mesh": mesh["id"], "constraints": cons,
                                                "options": {"target_vertices": 300}}, expect=202)["job"]
    assert server.wait_job(small)["state"] == "done"


def test_auto_constraints_method_must_be_known(server, mesh):
    status, msg = server.error("POST", "/api/constraints/auto", {"mesh": mesh["id"], "method": "random"})
    assert status == 400 and "random" in msg
