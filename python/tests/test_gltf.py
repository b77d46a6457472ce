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
    assert np.array_equal(V2, r.V)
    # polygons come back as polygons (the face structure is kept in the file)
    back = [np.asarray(f).tolist() for f in (F2 if isinstance(F2, list) else list(F2))]
    assert back == [f.tolist() for f in r.faces]
    # and a triangle mesh read from glTF remeshes like the arrays it holds
    tri = tmp_path / ("tri." + ext)
    hquad.write_mesh(tri, V, F)
    V3, F3 = hquad.read_mesh(tri)
    assert np.array_equal(V3, V) and np.array_equal(np.asarray(F3), F)


@pytest.mark.parametrize("ext", ["glb", "gltf"])
def test_malformed_gltf(tmp_path, ext):
    if not _library_writes(tmp_path, ext):
        pytest.skip(f"this build of the library does not read .{ext}")
    bad = tmp_path / ("bad." + ext)
    bad.write_bytes(b"glTF\x02\x00\x00\x00garbage" if ext == "glb" else b'{"asset": {"version": "2.0"}, "meshes": [')
    with pytest.raises(hquad.InputError, match="bad." + ext):
        hquad.read_mesh(bad)
