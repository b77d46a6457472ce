"""The module against the CLI on data/sample.obj: same mesh bytes, same
counts, same report keys, for the same options."""

import json
import re
import subprocess

import numpy as np
import pytest

import hquad

OPTION_SETS = [
    ({"target_vertices": 1200}, ["--target-vertices", "1200"]),
    ({"spacing": 0.25, "conforming": True}, ["--spacing", "0.25", "--conforming"]),
    ({"target_vertices": 800, "triangulate": True, "alpha": 0.0}, ["--target-vertices", "800", "--triangulate", "--alpha", "0"]),
    ({"target_vertices": 1000, "quads_only": True}, ["--target-vertices", "1000", "--quads-only"]),
    ({"target_vertices": 1000, "quads_only": True, "quads_method": "pair"},
     ["--target-vertices", "1000", "--quads-only", "--quads-method", "pair"]),
]


def keys_of(d):
    """Every key path of a nested dict (values of stages are timings)."""
    out = set()
    for k, v in d.items():
        out.add(k)
        if isinstance(v, dict) and k != "faces_by_size":
            out |= {k + "." + s for s in keys_of(v)}
    return out


@pytest.mark.parametrize("kwargs,flags", OPTION_SETS)
def test_remesh_is_byte_identical_to_the_cli(tmp_path, cli, sample, sample_path, sample_constraints_path, kwargs, flags):
    cli_out = tmp_path / "cli.obj"
    cli_report = tmp_path / "cli.json"
    subprocess.run(
        [cli, "remesh", str(sample_path), str(cli_out), "-c", str(sample_constraints_path), "--report", str(cli_report), "-q"]
        + flags,
        check=True,
    )
    V, F = sample
    r = hquad.remesh(V, F, constraints=sample_constraints_path, **kwargs)
    py_out = tmp_path / "py.obj"
    hquad.write_mesh(py_out, r.V, r.faces)
    assert py_out.read_bytes() == cli_out.read_bytes()

    report = json.loads(cli_report.read_text())
    assert r.V.shape == (report["vertices"], 3)
    assert len(r.faces) == report["faces"] == r.report["faces"]
    assert keys_of(r.report) == keys_of(report)
    for key in ("vertices", "faces", "faces_by_size", "spacing", "euler_characteristic", "attempts", "options"):
        if key == "options":
            assert {k: v for k, v in r.report[key].items() if k != "constraints"} == {
                k: v for k, v in report[key].items() if k != "constraints"
            }
        else:
            assert r.report[key] == report[key], key
    assert r.report["options"]["constraints"] == str(sample_constraints_path)
    assert r.report["input"] == "<arrays>" and r.report["output"] is None


def test_constraint_dict_equals_the_file(sample, sample_constraints_path):
    V, F = sample
    from_file = hquad.remesh(V, F, constraints=str(sample_constraints_path), target_vertices=600)
    spec = json.loads(sample_constraints_path.read_text())
    # numpy values are allowed in the dict
    spec["loops"][0]["vertices"] = np.asarray(spec["loops"][0]["vertices"], dtype=np.int32)
    from_dict = hquad.remesh(V, F, constraints=spec, target_vertices=600)
    assert np.array_equal(from_file.V, from_dict.V)
    assert np.array_equal(from_file.face_indices, from_dict.face_indices)
    assert from_dict.report["options"]["constraints"] == "constraints"


def test_info_matches_the_cli(cli, sample, sample_path):
    out = subprocess.run([cli, "info", str(sample_path), "--json", "-q"], check=True, capture_output=True, text=True)
    expected = json.loads(out.stdout)
    got = hquad.info(*sample)
    assert got.keys() == expected.keys()
    assert got["file"] == "<arrays>"
    for k in expected:
        if k != "file":
            assert got[k] == expected[k], k


def test_auto_constraints_match_the_cli(tmp_path, cli, sample, sample_path):
    path = tmp_path / "c.json"
    subprocess.run([cli, "constraints", str(sample_path), "-o", str(path), "-q"], check=True)
    assert hquad.auto_constraints(*sample) == json.loads(path.read_text())


def test_field_matches_the_cli(tmp_path, cli, sample, sample_path, sample_constraints_path):
    out = subprocess.run(
        [cli, "field", str(sample_path), "-c", str(sample_constraints_path), "--json", "-q"],
        check=True,
        capture_output=True,
        text=True,
    )
    expected = json.loads(out.stdout)
    f = hquad.field(*sample, constraints=sample_constraints_path)
    assert f.report.keys() == expected.keys()
    for k in ("minima", "maxima", "saddles", "morse_ok", "constraint_method", "constrained_vertices"):
        assert f.report[k] == expected[k], k
    # two loop constraints on the torus: no critical point at all (paper Fig. 10)
    assert f.morse_ok and len(f.minima) == len(f.maxima) == len(f.saddles) == 0
    V, _ = sample
    assert f.u.shape == (len(V),) and f.u.dtype == np.float64
    assert f.u.min() == 0.0 and f.u.max() == 1.0
    # the constraints used, resolved to input vertices (the loops' 32 vertices)
    assert len(f.constraints["points"]) == expected["constrained_vertices"] == 32
    # automatic constraints: point extrema, each an input vertex where u is extreme
    a = hquad.field(*sample)
    assert len(a.minima) == a.report["minima"] >= 1 and len(a.maxima) == a.report["maxima"] >= 1
    assert a.u[a.minima].min() == a.u.min() and a.u[a.maxima].max() == a.u.max()
    assert len(a.saddles) >= a.report["saddles"] and a.morse_ok == a.report["morse_ok"]


def test_remesh_from_a_field_equals_solving_it(sample, sample_constraints_path):
    V, F = sample
    f = hquad.field(V, F, constraints=sample_constraints_path)
    solved = hquad.remesh(V, F, constraints=sample_constraints_path, target_vertices=600)
    given = hquad.remesh(V, F, field=f, target_vertices=600)
    as_array = hquad.remesh(V, F, field=f.u, target_vertices=600)
    assert np.array_equal(solved.V, given.V) and np.array_equal(solved.face_indices, given.face_indices)
    assert np.array_equal(given.V, as_array.V)
    assert given.report["constraint_method"] == "field values"


def test_progress_is_called_for_each_stage_the_cli_prints(tmp_path, cli, sample, sample_path, sample_constraints_path):
    out = subprocess.run(
        [cli, "remesh", str(sample_path), str(tmp_path / "out.obj"),
         "-c", str(sample_constraints_path), "--target-vertices", "700"],
        check=True,
        capture_output=True,
        text=True,
    )
    cli_stages = [m.group(1) for m in re.finditer(r"^hquad: (\S+)\s+[0-9.]+ s", out.stderr, re.M)]
    calls = []
    r = hquad.remesh(*sample, constraints=sample_constraints_path, target_vertices=700,
                     progress=lambda stage, seconds: calls.append((stage, seconds)))
    assert [s for s, _ in calls] == [s for s in cli_stages if s != "write"]
    assert all(isinstance(s, float) and s >= 0 for _, s in calls)
    assert set(r.report["stages"]) - {"write"} <= {s for s, _ in calls}


def test_result_helpers(sample, sample_constraints_path):
    V, F = sample
    r = hquad.remesh(V, F, constraints=sample_constraints_path, target_vertices=600, conforming=True, triangulate=True)
    T = r.triangles()
    assert T.shape == (len(r.faces), 3) and T.dtype == np.int64
    assert np.array_equal(T.ravel(), r.face_indices)
    with pytest.raises(ValueError, match="corners"):
        r.quads()
    mixed = hquad.remesh(V, F, constraints=sample_constraints_path, target_vertices=600)
    sizes = np.diff(mixed.face_offsets)
    assert [len(f) for f in mixed.faces] == sizes.tolist()
    if np.all(sizes == 4):
        assert mixed.quads().shape == (len(sizes), 4)
    else:
        with pytest.raises(ValueError, match="not every face has 4 corners"):
            mixed.quads()
    assert "RemeshResult" in repr(mixed)
    quads = hquad.remesh(V, F, constraints=sample_constraints_path, target_vertices=600, quads_only=True)
    Q = quads.quads()
    assert Q.shape == (len(quads.faces), 4) and np.array_equal(Q.ravel(), quads.face_indices)
    assert quads.report["irregular_vertices"] == sum(n for k, n in quads.report["valence_histogram"].items() if k != "4")
    with pytest.raises(hquad.OptionError, match="contradict"):
        hquad.remesh(V, F, constraints=sample_constraints_path, target_vertices=600, quads_only=True, triangulate=True)
    with pytest.raises(hquad.OptionError, match="add --quads-only"):
        hquad.remesh(V, F, constraints=sample_constraints_path, target_vertices=600, quads_method="pair")
    with pytest.raises(hquad.OptionError, match="split or pair"):
        hquad.remesh(V, F, constraints=sample_constraints_path, target_vertices=600, quads_only=True, quads_method="x")
