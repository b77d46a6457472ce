"""Shared fixtures of the module's tests: the package (built into
build/python, or installed), the CLI beside it, and the sample mesh."""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("HQUAD_BUILD_DIR", REPO / "build"))

import hquad  # noqa: E402  (PYTHONPATH=build/python, see README)


@pytest.fixture(scope="session")
def cli():
    path = BUILD / "hquad"
    assert path.exists(), f"the CLI {path} is not built (set HQUAD_BUILD_DIR)"
    return str(path)


@pytest.fixture(scope="session")
def sample_path():
    return REPO / "data" / "sample.obj"


@pytest.fixture(scope="session")
def sample_constraints_path():
    return REPO / "data" / "sample_constraints.json"


@pytest.fixture(scope="session")
def sample(sample_path):
    """(V, F) of data/sample.obj, a closed genus-1 trefoil tube."""
    return hquad.read_mesh(sample_path)


@pytest.fixture(scope="session")
def tetra():
    """A closed tetrahedron: the smallest valid input."""
    import numpy as np

    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int64)
    return V, F
