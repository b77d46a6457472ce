"""sizing= (a wanted edge length per input vertex) and max_deviation= on numpy
arrays: the same runs as the CLI's --sizing and --max-deviation."""

import numpy as np
import pytest

import hquad


def test_constant_sizing_with_target_is_the_default_run(sample):
    V, F = sample
    plain = hquad.remesh(V, F, target_vertices=1500)
    sized = hquad.remesh(V, F, target_vertices=1500, sizing=np.full(len(V), 0.3))
    assert np.array_equal(plain.V, sized.V)
    assert np.array_equal(plain.face_indices, sized.face_indices)


def test_sizing_as_given_and_scaled(sample):
    V, F = sample
    h = np.full(len(V), 0.3)
    a = hquad.remesh(V, F, target_vertices=None, sizing=h)
    b = hquad.remesh(V, F, target_vertices=None, sizing=h, sizing_scale=0.5)
    assert a.report["spacing"] == pytest.approx(0.3)
    assert a.report["options"]["sizing"] == "given"
    assert 3.0 < len(b.V) / len(a.V) < 5.0


def test_bad_sizing_raises_option_error(sample):
    V, F = sample
    with pytest.raises(hquad.OptionError, match="the sizing field has 3 values but the mesh has"):
        hquad.remesh(V, F, sizing=np.ones(3))
    bad = np.full(len(V), 0.3)
    bad[4] = -1
    with pytest.raises(hquad.OptionError, match="the sizing value of input vertex 4 is -1"):
        hquad.remesh(V, F, sizing=bad)
    with pytest.raises(hquad.OptionError, match="target_vertices=None needs a sizing field"):
        hquad.remesh(V, F, target_vertices=None)


def test_max_deviation_reports_both_ways(sample):
    V, F = sample
    r = hquad.remesh(V, F, target_vertices=1500, max_deviation=0.004)
    d = r.report["max_deviation"]
    assert d["input_to_output"] <= 0.004 and d["output_to_input"] <= 0.004
    assert d["rounds"] >= 1
