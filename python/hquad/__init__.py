"""hquad: quad-dominant remeshing of triangle meshes with harmonic functions.

Meshes are numpy arrays: V, an (n, 3) float array, and F, an (m, 3) integer
array (or a list of polygons). Every function mirrors a subcommand of the
``hquad`` command line and returns the same reports, as dicts::

    import hquad
    V, F = hquad.read_mesh("bunny.obj")
    r = hquad.remesh(V, F, target_vertices=3000)
    hquad.write_mesh("bunny_quads.obj", r.V, r.faces)
    print(r.report["faces_by_size"])

Errors are raised as ``hquad.Error`` subclasses with the library's message
(``InputError``, ``TopologyError``, ``ConstraintError`` and ``OptionError``
are also ``ValueError``).
"""

from ._hquad import (  # noqa: F401  (the package's whole interface)
    __version__,
    ConstraintError,
    Error,
    Field,
    InputError,
    InternalError,
    IoError,
    OptionError,
    OutputError,
    RemeshResult,
    SolverError,
    TopologyError,
    auto_constraints,
    field,
    info,
    read_mesh,
    remesh,
    write_mesh,
)

__all__ = [
    "ConstraintError",
    "Error",
    "Field",
    "InputError",
    "InternalError",
    "IoError",
    "OptionError",
    "OutputError",
    "RemeshResult",
    "SolverError",
    "TopologyError",
    "auto_constraints",
    "field",
    "info",
    "read_mesh",
    "remesh",
    "write_mesh",
]
