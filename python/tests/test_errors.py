"""Every exception type from a bad input, with the library's message; bad
arrays raise, never crash the interpreter."""

import json

import numpy as np
import pytest

import hquad


def test_hierarchy():
    for cls in (hquad.InputError, hquad.TopologyError, hquad.ConstraintError, hquad.OptionError):
        assert issubclass(cls, hquad.Error) and issubclass(cls, ValueError)
    assert issubclass(hquad.IoError, OSError) and issubclass(hquad.OutputError, hquad.IoError)
    for cls in (hquad.SolverError, hquad.InternalError):
        assert issubclass(cls, hquad.Error) and issubclass(cls, RuntimeError)


@pytest.mark.parametrize(
    "V,F,match",
    [
        (np.zeros((4, 2)), np.array([[0, 1, 2]]), r"V must have shape \(n, 3\), not \(4, 2\)"),
        (np.zeros((0, 3)), np.array([[0, 1, 2]]), "V has no vertices"),
        (np.zeros((4, 3), dtype=np.int64), np.array([[0, 1, 2]]), "V must be a float32 or float64 array, not int64"),
        (np.zeros((4, 3)), np.array([[0, 1]]), r"F must have shape \(m, 3\)"),
        (np.zeros((4, 3)), np.zeros((1, 3)), "F must be an int32 or int64 array, not float64"),
        (np.zeros((4, 3)), np.zeros((0, 3), dtype=np.int64), "F has no faces"),
        (np.zeros((4, 3)), np.array([[0, 1, -1]]), "face 0 has the negative index -1"),
        (np.zeros((4, 3)), np.array([[0, 1, 2], [0, 1, 7]]), "face 1 refers to vertex 7 but there are only 4 vertices"),
        (np.array([[0, 0, 0], [1, 0, np.nan], [0, 1, 0]]), np.array([[0, 1, 2]]), "vertex 1 has a NaN or infinite z"),
        (np.array([[0, 0, 0], [np.inf, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]), "vertex 1 has a NaN or infinite x"),
        (np.zeros((4, 3)), [[0, 1, 2], [0, 1]], "face 1 has 2 vertices; a face needs at least 3"),
        (np.zeros((4, 3)), [[0, 1, 2], [0.5, 1, 2]], r"F\[1\] must hold integer vertex indices"),
        (np.zeros((4, 3)), "faces", "F must be an"),
        (None, np.array([[0, 1, 2]]), "V must be"),
    ],
)
def test_bad_arrays_raise_input_error(V, F, match):
    with pytest.raises(hquad.InputError, match=match):
        hquad.info(V, F)
    with pytest.raises(hquad.InputError, match=match):
        hquad.remesh(V, F)


def test_bad_files(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    with pytest.raises(hquad.InputError, match="bad.obj"):
        hquad.read_mesh(bad)
    with pytest.raises(hquad.IoError, match="missing.obj"):
        hquad.read_mesh(tmp_path / "missing.obj")
    with pytest.raises(hquad.InputError, match="mesh.xyz"):
        hquad.read_mesh(tmp_path / "mesh.xyz")


def test_write_errors(tmp_path, tetra):
    V, F = tetra
    with pytest.raises(hquad.IoError, match="no_such_folder"):
        hquad.write_mesh(tmp_path / "no_such_folder" / "x.obj", V, F)
    with pytest.raises(hquad.InputError, match="x.xyz"):
        hquad.write_mesh(tmp_path / "x.xyz", V, F)
    with pytest.raises(hquad.InputError, match="face 0 refers to vertex 9"):
        hquad.write_mesh(tmp_path / "x.obj", V, np.array([[0, 1, 9]]))
    assert list(tmp_path.iterdir()) == []


def test_topology_error():
    # Three triangles on one edge: cut into manifold sheets by default,
    # refused with strict=True.
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    assert hquad.info(V, F)["repairs"]["non_manifold_edges_split"] == 1
    with pytest.raises(hquad.TopologyError, match="non-manifold edge between vertices 0 and 1"):
        hquad.info(V, F, strict=True)


def test_constraint_errors(tmp_path, sample):
    V, F = sample
    with pytest.raises(hquad.ConstraintError, match=r"constraints: points\[0\]"):
        hquad.field(V, F, constraints={"points": [{"vertex": 10**6, "value": 0}, {"vertex": 1, "value": 1}]})
    with pytest.raises(hquad.ConstraintError, match="constraints"):
        hquad.field(V, F, constraints={"points": [{"vertex": object(), "value": 0}]})
    bad = tmp_path / "c.json"
    bad.write_text("{not json")
    with pytest.raises(hquad.ConstraintError, match="c.json"):
        hquad.remesh(V, F, constraints=bad)
    with pytest.raises(hquad.ConstraintError, match="missing.json"):
        hquad.remesh(V, F, constraints=tmp_path / "missing.json")


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"spacing": -1.0}, "spacing"),
        ({"spacing": float("nan")}, "spacing"),
        ({"target_vertices": 2}, "target-vertices"),
        ({"target_vertices": 0}, "target-vertices"),
        ({"weights": "uniform"}, "weights must be cotan or mean-value"),
        ({"tau": -1.0}, "tau"),
        ({"alpha": float("nan")}, "alpha"),
        ({"feature_angle": 400.0}, "feature"),
        ({"cluster_radius": -1.0}, "cluster_radius"),
        ({"auto_seed": "x"}, "auto_seed"),
        ({"progress": 3}, "progress must be a callable"),
        ({"field": np.zeros(5)}, "the field has 5 values"),
        ({"field": np.zeros((3, 3))}, "field must be a 1-D array"),
        ({"constraints": 12}, "constraints must be a path"),
    ],
)
def test_option_errors(tetra, kwargs, match):
    with pytest.raises(hquad.OptionError, match=match):
        hquad.remesh(*tetra, **kwargs)


def test_field_with_constraints_is_refused(sample, sample_constraints_path):
    V, F = sample
    u = np.linspace(0, 1, len(V))
    with pytest.raises(hquad.OptionError, match="cannot be combined"):
        hquad.remesh(V, F, field=u, constraints=sample_constraints_path)
    u[5] = np.nan
    with pytest.raises(hquad.OptionError, match="NaN"):
        hquad.remesh(V, F, field=u)


def test_progress_exception_propagates(tetra, sample):
    def boom(stage, seconds):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        hquad.remesh(*sample, target_vertices=300, progress=boom)


@pytest.mark.parametrize(
    "kind",
    ["Error", "InputError", "TopologyError", "ConstraintError", "OptionError", "IoError", "OutputError",
     "SolverError", "InternalError"],
)
def test_every_library_error_becomes_its_python_class(kind):
    from hquad import _hquad

    cls = getattr(hquad, kind)
    with pytest.raises(cls) as info:
        _hquad._raise_library_error(kind, f"the {kind} message")
    assert type(info.value) is cls and str(info.value) == f"the {kind} message"


def torus(n=48, m=16, R=1.0, r=0.35):
    """(V, F) of a closed torus grid: n x m vertices."""
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a, b = 2 * np.pi * i.ravel() / n, 2 * np.pi * j.ravel() / m
    V = np.stack([(R + r * np.cos(b)) * np.cos(a), (R + r * np.cos(b)) * np.sin(a), r * np.sin(b)], axis=1)
    idx = lambda p, q: (p % n) * m + (q % m)  # noqa: E731
    F = []
    for p in range(n):
        for q in range(m):
            F += [[idx(p, q), idx(p + 1, q), idx(p + 1, q + 1)], [idx(p, q), idx(p + 1, q + 1), idx(p, q + 1)]]
    return V, np.array(F)


def test_noise_field_is_an_internal_error():
    # docs/ERRORS.md: a field of noise gives no net that cuts the surface
    # into disks, after every retry.
    V, F = torus()
    u = np.random.default_rng(19).uniform(0.0, 1.0, len(V))
    with pytest.raises(hquad.InternalError, match="no valid output mesh could be built"):
        hquad.remesh(V, F, field=u, target_vertices=300)
    # a constant field has no gradient: a bad option
    with pytest.raises(hquad.OptionError, match="the field is constant"):
        hquad.remesh(V, F, field=np.full(len(V), 0.5))
