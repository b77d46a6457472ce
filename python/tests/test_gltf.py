"""glTF through the module: runs once the library reads and writes .glb and
.gltf (read_mesh / write_mesh dispatch on the extension)."""

import numpy as np
import pytest

import hquad


def _library_writes(tmp_path, ext):
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    try:
        hquad.write_mesh(tmp_path / ("probe." + ext), V, F)
    except hquad.InputError as e:
        if "unknown mesh format" in str(e):  # this build has no glTF
            return False
        raise
    return True


@pytest.mark.parametrize("ext", ["glb", "gltf"])
def test_gltf_round_trip(tmp_path, sample, ext):
    if not _library_writes(tmp_path, ext):
        pytest.skip(f"this build of the library does not write .{ext}")
    V, F = sample
    r = hquad.remesh(V, F, target_vertices=400)
    path = tmp_path / ("quads." + ext)
    hquad.write_mesh(path, r.V, r.faces)
    V2, F2 = hquad.read_mesh(path)
    # glTF positions are float32: the same points to float32 rounding
    scale = np.abs(r.V).max()
    assert V2.shape == r.V.shape and np.allclose(V2, r.V, rtol=0, atol=1e-6 * scale)
    back = [np.asarray(f).tolist() for f in (F2 if isinstance(F2, list) else list(F2))]
    if all(len(f) == 3 for f in back) and any(len(f) != 3 for f in r.faces):
        # read back as the triangulated primitive: each polygon of k corners as k - 2 triangles
        assert len(back) == sum(len(f) - 2 for f in r.faces)
    else:
        # the polygon structure kept in the file comes back
        assert back == [f.tolist() for f in r.faces]
    # a triangle mesh read from glTF holds the arrays written, and remeshes
    tri = tmp_path / ("tri." + ext)
    hquad.write_mesh(tri, V, F)
    V3, F3 = hquad.read_mesh(tri)
    assert np.allclose(V3, V, rtol=0, atol=1e-6 * np.abs(V).max()) and np.array_equal(np.asarray(F3), F)
    again = hquad.remesh(V3, F3, target_vertices=400)
    assert again.report["euler_characteristic"] == r.report["euler_characteristic"]


@pytest.mark.parametrize("ext", ["glb", "gltf"])
def test_malformed_gltf(tmp_path, ext):
    if not _library_writes(tmp_path, ext):
        pytest.skip(f"this build of the library does not read .{ext}")
    bad = tmp_path / ("bad." + ext)
    bad.write_bytes(b"glTF\x02\x00\x00\x00garbage" if ext == "glb" else b'{"asset": {"version": "2.0"}, "meshes": [')
    with pytest.raises(hquad.InputError, match="bad." + ext):
        hquad.read_mesh(bad)
