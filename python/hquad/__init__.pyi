# Type stubs of the hquad package (the compiled module hquad._hquad).
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, "os.PathLike[str]"]
Vertices = npt.ArrayLike  # (n, 3) float32 or float64
Faces = Union[npt.ArrayLike, Sequence[npt.ArrayLike]]  # (m, k) int32/int64, or polygons
Constraints = Union[None, Dict[str, Any], PathLike]
Seed = Union[None, int, Sequence[float]]
Progress = Optional[Callable[[str, float], Any]]

class Error(Exception): ...
class InputError(Error, ValueError): ...
class TopologyError(Error, ValueError): ...
class ConstraintError(Error, ValueError): ...
class OptionError(Error, ValueError): ...
class IoError(Error, OSError): ...
class OutputError(IoError): ...
class SolverError(Error, RuntimeError): ...
class InternalError(Error, RuntimeError): ...

class Field:
    @property
    def u(self) -> npt.NDArray[np.float64]: ...
    @property
    def minima(self) -> npt.NDArray[np.int64]: ...
    @property
    def maxima(self) -> npt.NDArray[np.int64]: ...
    @property
    def saddles(self) -> npt.NDArray[np.int64]: ...
    @property
    def morse_ok(self) -> bool: ...
    @property
    def constraints(self) -> Dict[str, Any]: ...
    @property
    def report(self) -> Dict[str, Any]: ...

class RemeshResult:
    @property
    def V(self) -> npt.NDArray[np.float64]: ...
    @property
    def faces(self) -> List[npt.NDArray[np.int64]]: ...
    @property
    def face_offsets(self) -> npt.NDArray[np.int64]: ...
    @property
    def face_indices(self) -> npt.NDArray[np.int64]: ...
    @property
    def report(self) -> Dict[str, Any]: ...
    def quads(self) -> npt.NDArray[np.int64]: ...
    def triangles(self) -> npt.NDArray[np.int64]: ...

def read_mesh(path: PathLike) -> Tuple[npt.NDArray[np.float64], Union[npt.NDArray[np.int64], List[npt.NDArray[np.int64]]]]: ...
def write_mesh(path: PathLike, V: Vertices, faces: Faces) -> None: ...
def info(V: Vertices, F: Faces, *, weld: float = ..., strict: bool = False) -> Dict[str, Any]: ...
def field(
    V: Vertices,
    F: Faces,
    constraints: Constraints = None,
    weights: str = "cotan",
    auto_seed: Seed = None,
    cluster_radius: Optional[float] = None,
    *,
    diameter: bool = False,
    weld: float = ...,
    strict: bool = False,
    progress: Progress = None,
) -> Field: ...
def auto_constraints(
    V: Vertices,
    F: Faces,
    auto_seed: Seed = None,
    cluster_radius: Optional[float] = None,
    *,
    diameter: bool = False,
    weld: float = ...,
    strict: bool = False,
    progress: Progress = None,
) -> Dict[str, Any]: ...
def remesh(
    V: Vertices,
    F: Faces,
    constraints: Constraints = None,
    target_vertices: Optional[int] = 5000,
    spacing: Optional[float] = None,
    alpha: float = 1,
    tau: float = 0.5,
    weights: str = "cotan",
    features: bool = True,
    feature_angle: float = 40,
    conforming: bool = False,
    triangulate: bool = False,
    keep_t_junctions: bool = False,
    field: Union[None, Field, npt.ArrayLike] = None,
    progress: Progress = None,
    *,
    auto_seed: Seed = None,
    cluster_radius: Optional[float] = None,
    diameter: bool = False,
    weld: float = ...,
    strict: bool = False,
    symmetry: str = "",
    symmetry_plane: Optional[Sequence[float]] = None,
    symmetry_tolerance: float = 0.001,
    quads_only: bool = False,
    quads_method: str = "",
    sizing: Optional[npt.ArrayLike] = None,
    sizing_scale: float = 1,
    max_deviation: float = 0,
    max_vertices: int = 0,
) -> RemeshResult: ...
