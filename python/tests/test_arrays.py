"""Arrays in every accepted dtype and memory order give the same results,
and outputs have the documented dtypes and shapes."""

import numpy as np
import pytest

import hquad


def layouts(V, F):
    """(name, V, F) in every accepted dtype and order, each holding the same values."""
    out = []
    for vt in (np.float64, np.float32):
        for ft in (np.int64, np.int32):
            Vc = np.ascontiguousarray(V, dtype=vt)
            Fc = np.ascontiguousarray(F, dtype=ft)
            out.append((f"{vt.__name__}/{ft.__name__}/C", Vc, Fc))
            out.append((f"{vt.__name__}/{ft.__name__}/F", np.asfortranarray(Vc), np.asfortranarray(Fc)))
            # strided views: every other column of a wider array, rows reversed twice
            Vw = np.zeros((len(V), 6), dtype=vt)
            Vw[:, ::2] = Vc
            Fw = np.zeros((len(F), 6), dtype=ft)
            Fw[:, 1::2] = Fc
            out.append((f"{vt.__name__}/{ft.__name__}/strided", Vw[:, ::2][::-1][::-1], Fw[:, 1::2]))
    return out


def test_every_layout_gives_the_same_result(sample):
    V, F = sample
    results = {}
    for name, Vx, Fx in layouts(V, F):
        assert not (name.endswith("strided") and Vx.flags.c_contiguous)
        r = hquad.remesh(Vx, Fx, target_vertices=300, spacing=None)
        results[name] = r
    for precision in ("float64", "float32"):
        same = [r for n, r in results.items() if n.startswith(precision)]
        for r in same[1:]:
            assert np.array_equal(r.V, same[0].V)
            assert np.array_equal(r.face_indices, same[0].face_indices)
    # float32 input is the float64 mesh rounded: close, not necessarily equal
    assert results["float32/int32/C"].report["euler_characteristic"] == 0


def test_info_in_every_layout(tetra):
    V, F = tetra
    ref = hquad.info(V, F)
    for name, Vx, Fx in layouts(V, F):
        assert hquad.info(Vx, Fx) == ref, name
    assert ref["vertices"] == 4 and ref["faces"] == 4 and ref["genus"] == 0
    # plain lists and unsigned indices work too
    assert hquad.info(V.tolist(), F.tolist()) == ref
    assert hquad.info(V, F.astype(np.uint32)) == ref
    assert hquad.info(V.astype(int).tolist(), F) == ref  # integer coordinates in a list are read as float64


def test_polygon_faces_as_lists(tmp_path):
    # A cube of quads, as a list of index lists and as an (m, 4) array.
    V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    quads = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
    a = hquad.info(V, quads)
    b = hquad.info(V, np.array(quads))
    c = hquad.info(V, [np.array(q, dtype=np.int32) for q in quads])
    assert a == b == c and a["faces"] == 12 and a["repairs"]["triangulated_polygons"] == 6
    path = tmp_path / "cube.obj"
    hquad.write_mesh(path, V, quads)
    V2, F2 = hquad.read_mesh(path)
    assert V2.dtype == np.float64 and np.array_equal(V2, V)
    assert F2.dtype == np.int64 and F2.shape == (6, 4) and F2.tolist() == quads
    mixed = quads[:5] + [[1, 5, 7], [1, 7, 3]]
    hquad.write_mesh(path, V, mixed)
    _, F3 = hquad.read_mesh(path)
    assert isinstance(F3, list) and [f.tolist() for f in F3] == mixed


def test_big_endian_is_refused_clearly(tetra):
    V, F = tetra
    with pytest.raises(hquad.InputError, match="byte order"):
        hquad.info(V.astype(">f8"), F)


def test_output_arrays(sample):
    r = hquad.remesh(*sample, target_vertices=300)
    assert r.V.dtype == np.float64 and r.V.ndim == 2 and r.V.shape[1] == 3 and r.V.flags.c_contiguous
    assert r.face_offsets.dtype == np.int64 and r.face_indices.dtype == np.int64
    assert r.face_offsets[0] == 0 and r.face_offsets[-1] == len(r.face_indices)
    assert all(f.dtype == np.int64 for f in r.faces)
    assert r.face_indices.max() < len(r.V)
    f = hquad.field(*sample)
    assert f.minima.dtype == np.int64 and f.u.dtype == np.float64
