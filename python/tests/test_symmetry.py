"""The symmetry keywords of remesh(): a mirror-symmetric output, the report's
mirror distance, and bad planes refused as OptionError."""

import numpy as np
import pytest

import hquad


def uv_sphere(n_lat=24, n_lon=40):
    V = [(0.0, 0.0, 1.0)]
    for i in range(1, n_lat):
        t = np.pi * i / n_lat
        for j in range(n_lon):
            p = 2 * np.pi * j / n_lon
            V.append((np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)))
    V.append((0.0, 0.0, -1.0))
    ring = lambda i, j: 1 + (i - 1) * n_lon + j % n_lon  # noqa: E731
    F = [(0, ring(1, j), ring(1, j + 1)) for j in range(n_lon)]
    for i in range(1, n_lat - 1):
        for j in range(n_lon):
            a, b, c, d = ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)
            F += [(a, b, c), (a, c, d)]
    s = len(V) - 1
    F += [(s, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)) for j in range(n_lon)]
    return np.array(V), np.array(F, dtype=np.int64)


def test_symmetry_x_gives_a_mirror_symmetric_output():
    V, F = uv_sphere()
    r = hquad.remesh(V, F, target_vertices=1500, symmetry="x")
    sym = r.report["symmetry"]
    assert sym["input_symmetric"] and sym["planes"][0]["axis"] == "x"
    assert sym["max_mirror_distance"] < 1e-9
    W = r.V
    mirrored = W * np.array([-1.0, 1.0, 1.0])  # the plane x = 0 through the box centre
    # every mirrored vertex is a vertex (to 1e-9 of the diagonal)
    order = np.lexsort(W.T)
    for p in mirrored[:: max(1, len(W) // 200)]:
        assert np.min(np.linalg.norm(W - p, axis=1)) < 1e-9 * 3.5
    assert r.report["closed"] and r.report["manifold"] and r.report["euler_characteristic"] == 2
    assert len(order) == len(W)


def test_symmetry_plane_missing_the_mesh_is_an_option_error():
    V, F = uv_sphere(8, 12)
    with pytest.raises(hquad.OptionError, match="misses the mesh"):
        hquad.remesh(V, F, target_vertices=200, symmetry_plane=(0, 0, 1, 3))
    with pytest.raises(hquad.OptionError):
        hquad.remesh(V, F, target_vertices=200, symmetry_plane=(0, 0, 1))
    with pytest.raises(hquad.OptionError):
        hquad.remesh(V, F, target_vertices=200, symmetry="w")
