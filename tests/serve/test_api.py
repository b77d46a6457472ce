"""Every endpoint of `hquad serve` (docs/SERVER.md) through a real HTTP
client against a real server on a free port, on the sample mesh."""

import json
import struct
import subprocess

from conftest import BUILD, SAMPLE, SAMPLE_CONSTRAINTS

TARGET = 500  # small, so a remesh of the sample takes a fraction of a second


def u32s(data, offset, n):
    return list(struct.unpack_from(f"<{n}I", data, offset)), offset + 4 * n


def f32s(data, offset, n):
    return list(struct.unpack_from(f"<{n}f", data, offset)), offset + 4 * n


def cli_json(*args):
    out = subprocess.run([str(BUILD / "hquad"), *map(str, args)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def test_state_before_and_after_a_mesh(server):
    s = server.json("GET", "/api/state")
    assert s["version"] and s["limits"]["upload_bytes"] == 256 << 20
    assert "mesh" in s
    info = server.upload(SAMPLE)
    s = server.json("GET", "/api/state")
    assert s["mesh"]["id"] == info["id"]


def test_url_is_the_first_line_and_on_loopback(server):
    assert server.url == f"http://127.0.0.1:{server.port}/"
    assert server.port > 0


def test_mesh_info_is_what_hquad_info_json_prints(server, loaded):
    assert loaded["id"].startswith("m") and loaded["name"] == "sample.obj"
    cli = cli_json("info", SAMPLE, "--json")
    ours = dict(loaded["info"])
    assert ours.pop("file") == "sample.obj"
    cli.pop("file")
    assert ours == cli
    lo, hi = loaded["bbox"]
    assert all(a < b for a, b in zip(lo, hi))
    assert abs(loaded["diagonal"] - cli["bbox_diagonal"]) < 1e-12


def test_ids_increase_with_each_upload(server):
    a = server.upload(SAMPLE)
    b = server.upload(SAMPLE)
    assert int(b["id"][1:]) > int(a["id"][1:])


def test_geometry_is_the_prepared_mesh_as_binary(server, loaded):
    mesh = server.upload(SAMPLE)
    status, headers, data = server.request("GET", "/api/mesh/geometry")
    assert status == 200 and headers["content-type"] == "application/octet-stream"
    assert headers["x-hquad-mesh"] == mesh["id"]
    (nv, nt), off = u32s(data, 0, 2)
    assert nv == mesh["info"]["vertices"] and nt == mesh["info"]["faces"]
    assert len(data) == 8 + 4 * (3 * nv + 3 * nt + nv)
    pos, off = f32s(data, off, 3 * nv)
    tris, off = u32s(data, off, 3 * nt)
    inputs, off = u32s(data, off, nv)
    assert max(tris) == nv - 1
    assert max(inputs) < mesh["info"]["input_vertices"]
    lo, hi = mesh["bbox"]
    for k in range(3):
        assert abs(min(pos[k::3]) - lo[k]) < 1e-5 and abs(max(pos[k::3]) - hi[k]) < 1e-5
    # The sample is read as is (no weld merges): input vertex v is prepared vertex v's origin.
    assert sorted(inputs) == list(range(nv))


def field(server, mesh, constraints, **extra):
    return server.json("POST", "/api/field", {"mesh": mesh["id"], "constraints": constraints, **extra})


def test_field_of_the_loop_constraints_has_no_critical_points(server):
    mesh = server.upload(SAMPLE)
    cons = json.loads(SAMPLE_CONSTRAINTS.read_text())
    f = field(server, mesh, cons)
    assert f["mesh"] == mesh["id"] and f["field"].startswith("f")
    assert f["morse_ok"] and f["weights"] in ("cotan", "mean-value")
    # Two constraint loops are the minimum and maximum plateaus; nothing else.
    assert f["critical"]["saddles"] == []
    assert sorted(f["critical"]["minima"][0]) == cons["loops"][0]["vertices"]
    assert sorted(f["critical"]["maxima"][0]) == cons["loops"][1]["vertices"]
    status, headers, data = server.request("GET", f"/api/field/{f['field']}")
    assert status == 200 and headers["x-hquad-mesh"] == mesh["id"]
    u, _ = f32s(data, 0, len(data) // 4)
    assert len(u) == mesh["info"]["vertices"]
    assert min(u) == 0.0 and max(u) == 1.0


def test_point_constraints_give_markers_at_their_vertices(server):
    mesh = server.upload(SAMPLE)
    f = field(server, mesh, {"points": [{"vertex": 10, "value": "min"}, {"vertex": 1930, "value": "max"}]},
              weights="mean-value")
    assert f["weights"] == "mean-value"
    kinds = {p["kind"] for p in f["points"]}
    assert {"min", "max"} <= kinds
    mins = [p for p in f["points"] if p["kind"] == "min"]
    assert [10] in f["critical"]["minima"] and any(p["input_vertex"] == 10 for p in mins)
    assert all(len(p["position"]) == 3 and p["multiplicity"] >= 1 for p in f["points"])
    # On a torus, min - saddles + max = 0.
    n_sad = sum(p["multiplicity"] for p in f["points"] if p["kind"] == "saddle")
    assert f["morse_ok"] and n_sad == len(f["critical"]["minima"]) + len(f["critical"]["maxima"])


def test_automatic_field_and_constraint_objects(server):
    mesh = server.upload(SAMPLE)
    f = field(server, mesh, {})
    assert f["constraint_method"] == "auto" and f["critical"]["minima"] and f["critical"]["maxima"]
    for method in ("auto", "diameter"):
        c = server.json("POST", "/api/constraints/auto", {"mesh": mesh["id"], "method": method})
        assert c["points"], c
        # The object is a constraint file: it goes back in as it came.
        g = field(server, mesh, c)
        assert g["constraint_method"] == "file" and g["morse_ok"]


def test_remesh_runs_to_done_with_mesh_lines_downloads_and_report(server, tmp_path):
    mesh = server.upload(SAMPLE)
    cons = json.loads(SAMPLE_CONSTRAINTS.read_text())
    r = server.json("POST", "/api/remesh",
                    {"mesh": mesh["id"], "constraints": cons, "options": {"target_vertices": TARGET}}, expect=202)
    s = server.wait_job(r["job"])
    assert s["state"] == "done", s
    assert s["fraction"] == 1.0 and "tracing" in s["stages_done"] and "field" in s["stages_done"]
    report = s["report"]
    assert abs(report["vertices"] - TARGET) <= 0.1 * TARGET

    status, _, data = server.request("GET", f"/api/remesh/{r['job']}/mesh")
    assert status == 200
    (nv, nf), off = u32s(data, 0, 2)
    assert nv == report["vertices"] and nf == report["faces"]
    _, off = f32s(data, off, 3 * nv)
    sizes, off = u32s(data, off, nf)
    idx, off = u32s(data, off, sum(sizes))
    assert off == len(data) and max(idx) == nv - 1 and min(sizes) >= 3

    status, _, data = server.request("GET", f"/api/remesh/{r['job']}/lines")
    assert status == 200
    (n,), off = u32s(data, 0, 1)
    families = []
    for _ in range(n):
        (fam, npts), off = u32s(data, off, 2)
        families.append(fam)
        _, off = f32s(data, off, 3 * npts)
    assert off == len(data)
    assert families.count(0) == report["gradient_lines"] and families.count(1) == report["isolines"]

    # The download is byte for byte what `hquad remesh` writes with the same options.
    (tmp_path / "c.json").write_text(json.dumps(cons))
    subprocess.run([str(BUILD / "hquad"), "remesh", str(SAMPLE), str(tmp_path / "cli.obj"), "-c",
                    str(tmp_path / "c.json"), "--target-vertices", str(TARGET), "-q"], check=True)
    status, headers, data = server.request("GET", f"/api/remesh/{r['job']}/download?format=obj")
    assert status == 200 and 'filename="remeshed.obj"' in headers["content-disposition"]
    assert data == (tmp_path / "cli.obj").read_bytes()
    for fmt in ("ply", "off", "gltf", "glb"):
        status, headers, data = server.request("GET", f"/api/remesh/{r['job']}/download?format={fmt}")
        assert status == 200 and f'remeshed.{fmt}' in headers["content-disposition"] and data
    status, headers, data = server.request("GET", f"/api/remesh/{r['job']}/report")
    assert status == 200 and "attachment" in headers["content-disposition"]
    assert json.loads(data)["vertices"] == report["vertices"]


def test_remesh_options_by_their_cli_names(server):
    mesh = server.upload(SAMPLE)
    cons = json.loads(SAMPLE_CONSTRAINTS.read_text())
    r = server.json("POST", "/api/remesh", {"mesh": mesh["id"], "constraints": cons, "options": {
        "target_vertices": "400", "conforming": True, "alpha": 0, "keep_t_junctions": False,
        "weights": "mean-value", "no_features": True}}, expect=202)
    s = server.wait_job(r["job"])
    assert s["state"] == "done", s
    opts = s["report"]["options"]
    assert opts["conforming"] is True and opts["alpha"] == 0 and opts["weights"] == "mean-value"
    assert opts["target_vertices"] == 400
    assert set(s["report"]["faces_by_size"]) <= {"3", "4"}


def test_a_new_remesh_supersedes_the_running_one(server):
    mesh = server.upload(SAMPLE)
    cons = json.loads(SAMPLE_CONSTRAINTS.read_text())
    body = {"mesh": mesh["id"], "constraints": cons, "options": {"target_vertices": 20000}}
    first = server.json("POST", "/api/remesh", body, expect=202)["job"]
    body["options"] = {"target_vertices": TARGET}
    second = server.json("POST", "/api/remesh", body, expect=202)["job"]
    assert second != first
    assert server.wait_job(first)["state"] == "cancelled"
    s = server.wait_job(second)
    assert s["state"] == "done"
    status, msg = server.error("GET", f"/api/remesh/{first}/mesh")
    assert status == 409 and "cancelled" in msg


def test_a_failed_job_reports_its_error(server):
    mesh = server.upload(SAMPLE)
    # Two constraints of one value: found when the job solves its field (the
    # request itself is well formed), so the job fails with the library's message.
    r = server.json("POST", "/api/remesh", {"mesh": mesh["id"], "constraints": {
        "points": [{"vertex": 0, "value": 0.5}, {"vertex": 1000, "value": 0.5}]}, "options": {}}, expect=202)
    s = server.wait_job(r["job"])
    assert s["state"] == "failed" and "two distinct constraint values" in s["error"], s
    assert "report" not in s
