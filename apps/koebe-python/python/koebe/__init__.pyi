# Type stubs of the public API of the koebe package (koebe/__init__.py holds the implementation
# and the full docstrings; these give the types, with a line on each item). Arrays in are
# anything numpy.asarray takes (converted once); arrays out are float64 coordinates and int64
# indices.
import os
from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from ._native import BadInputError as BadInputError
from ._native import KoebeError as KoebeError
from ._native import TopologyError as TopologyError
from ._results import Distortion as Distortion
from ._results import ImageRegistration as ImageRegistration
from ._results import MapResult as MapResult
from ._results import Registration as Registration
from ._results import RemeshResult as RemeshResult
from ._results import RepairResult as RepairResult
from ._results import RouteEmbedding as RouteEmbedding
from ._results import RouteStudy as RouteStudy
from ._results import SphereRegistration as SphereRegistration

__version__: str
__all__ = [
    "KoebeError", "BadInputError", "TopologyError", "KoebeWarning", "MapResult", "Distortion",
    "RepairResult", "Registration", "SphereRegistration", "ImageRegistration", "Bff", "Mesh",
    "read_mesh", "read_overlay", "write_mesh", "info", "repair", "disk_map", "sphere_map",
    "annulus_map", "rectangle_map", "circle_domain_map", "slit_map", "torus_map", "hyperbolic_map",
    "flatten", "ricci_flow", "distortion", "register", "resample_overlay", "register_images",
    "RemeshResult", "remesh", "quality", "RouteStudy", "RouteEmbedding", "route_simulate",
    "route_embed",
]

_F64 = npt.NDArray[np.float64]
_I64 = npt.NDArray[np.int64]
Progress = Optional[Callable[[str, float], Any]]
PathLike = Union[str, os.PathLike[str]]
# A map's mesh: the arrays V (with F), or a built Mesh (with no F).
_MeshLike = Union[npt.ArrayLike, Mesh]
# Rows (vertex, values...) given as an array or as {vertex: value(s)}.
_VertexRows = Union[npt.ArrayLike, Mapping[int, Union[float, Sequence[float]]]]

class KoebeWarning(UserWarning):
    """A caveat the command line prints as a warning; the call went through."""

@overload
def read_mesh(path: PathLike, return_info: Literal[False] = ...) -> Tuple[_F64, _I64]:
    """Reads a mesh file as ``(V, F)``."""
@overload
def read_mesh(path: PathLike, return_info: Literal[True]) -> Tuple[_F64, _I64, Dict[str, Any]]:
    """Reads a mesh file as ``(V, F, info)``."""
def read_overlay(path: PathLike) -> _F64:
    """Reads a per-vertex overlay."""
def write_mesh(path: PathLike, V: npt.ArrayLike, F: npt.ArrayLike,
               uv: Optional[npt.ArrayLike] = None) -> None:
    """Writes a mesh in the format its name says."""
def info(V: _MeshLike, F: Optional[npt.ArrayLike] = None) -> Dict[str, Any]:
    """``koebe info --json``."""
def repair(V: _MeshLike, F: Optional[npt.ArrayLike] = None, weld: bool = True,
           weld_tolerance: Optional[float] = None,
           largest_component: bool = False) -> RepairResult:
    """``koebe repair``."""
def disk_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None, method: str = "bff",
             boundary: Optional[str] = None, corners: Optional[npt.ArrayLike] = None,
             points: Optional[npt.ArrayLike] = None, angles: Optional[_VertexRows] = None,
             progress: Progress = None) -> MapResult:
    """``koebe disk``."""
def sphere_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None, refine: str = "conformal",
               center: str = "area", landmarks: Union[None, PathLike, _VertexRows] = None,
               progress: Progress = None) -> MapResult:
    """``koebe sphere``."""
def annulus_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None, outer_loop: Optional[int] = None,
                progress: Progress = None) -> MapResult:
    """``koebe annulus``."""
def rectangle_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None,
                  corners: Union[None, str, npt.ArrayLike] = None, tube: bool = False,
                  progress: Progress = None) -> MapResult:
    """``koebe rectangle``."""
def circle_domain_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None, outer_loop: Optional[int] = None,
                      progress: Progress = None) -> MapResult:
    """``koebe circle-domain``."""
def slit_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None, kind: Optional[str] = None,
             outer_loop: Optional[int] = None,
             inner_loop: Optional[int] = None, progress: Progress = None) -> MapResult:
    """``koebe slit``."""
def torus_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None, domain: str = "cut",
              progress: Progress = None) -> MapResult:
    """``koebe torus``."""
def hyperbolic_map(V: _MeshLike, F: Optional[npt.ArrayLike] = None, progress: Progress = None) -> MapResult:
    """``koebe hyperbolic``."""
def flatten(V: _MeshLike, F: Optional[npt.ArrayLike] = None, cones: Union[PathLike, _VertexRows] = "none",
            quarter_turns: bool = False, progress: Progress = None) -> MapResult:
    """``koebe flatten``."""
def ricci_flow(V: _MeshLike, F: Optional[npt.ArrayLike] = None, target: Union[PathLike, npt.ArrayLike] = "flat",
               flow: str = "yamabe", scheme: str = "tangency",
               progress: Progress = None) -> MapResult:
    """``koebe ricci``."""
def distortion(V: _MeshLike, F: Optional[npt.ArrayLike] = None,
               uv: Optional[npt.ArrayLike] = None) -> Distortion:
    """Distortion measures of a planar map."""
# register's and resample_overlay's leading arguments: each surface the arrays V, F or a Mesh
# in one slot, the arguments after it moving up (register(source, target, landmarks)).
_Landmarks = Union[None, npt.ArrayLike, Mapping[int, int]]
@overload
def register(V: _MeshLike, F: Optional[Union[_MeshLike, _Landmarks]] = None,
             target_V: Optional[Union[_MeshLike, _Landmarks]] = None,
             target_F: Optional[npt.ArrayLike] = None, landmarks: _Landmarks = None,
             prior: str = "spline", identity_truth: bool = False,
             domain: Literal["disk"] = "disk", curves: None = None, feature: None = None,
             progress: Progress = None) -> Registration:
    """``koebe register`` through the unit disk."""
@overload
def register(V: _MeshLike, F: Optional[Union[_MeshLike, _Landmarks]] = None,
             target_V: Optional[Union[_MeshLike, _Landmarks]] = None,
             target_F: Optional[npt.ArrayLike] = None, landmarks: _Landmarks = None,
             prior: str = "spline", identity_truth: bool = False, *,
             domain: Literal["sphere"],
             curves: Optional[Sequence[Tuple[npt.ArrayLike, npt.ArrayLike]]] = None,
             feature: Optional[Tuple[npt.ArrayLike, npt.ArrayLike]] = None,
             progress: Progress = None) -> SphereRegistration:
    """``koebe register --domain sphere``."""
def resample_overlay(target_V: _MeshLike, target_F: Optional[npt.ArrayLike] = None,
                     overlay: Optional[Union[npt.ArrayLike, Registration, SphereRegistration]] = None,
                     registration: Optional[Union[Registration, SphereRegistration]] = None) -> _F64:
    """A target overlay carried onto the source through a registration."""
def register_images(moving: npt.ArrayLike, fixed: npt.ArrayLike,
                    landmarks: Optional[Tuple[npt.ArrayLike, npt.ArrayLike]] = None,
                    mesh_cells: int = 256, levels: int = 6, iterations: int = 60,
                    max_modulus: float = 0.9) -> ImageRegistration:
    """``koebe register-images``."""
def remesh(V: _MeshLike, F: Optional[npt.ArrayLike] = None, target_vertices: Optional[int] = None,
           edge_length: Optional[float] = None, adaptive: float = 0.0,
           sampling: Literal["sizing", "transport"] = "sizing", min_angle: float = 30.0,
           max_deviation: Optional[float] = None, features: Optional[float] = None,
           keep_boundary: bool = False, progress: Progress = None) -> RemeshResult:
    """``koebe remesh``."""
def quality(V: _MeshLike, F: Optional[npt.ArrayLike] = None, reference_V: Optional[_MeshLike] = None,
            reference_F: Optional[npt.ArrayLike] = None) -> Dict[str, Any]:
    """``koebe quality --json``."""

def route_simulate(field: Union[PathLike, npt.ArrayLike], nodes: int = 1000, radius: float = 1.0,
                   model: str = "udg", deployment: str = "uniform", seed: int = 1,
                   pairs: int = 1000, reflections: int = 2, progress: Progress = None, *,
                   holes: Sequence[npt.ArrayLike] = ()) -> RouteStudy:
    """``koebe route simulate`` in a field file or polygon."""
def route_embed(network: Union[PathLike, npt.ArrayLike], packing: bool = False,
                progress: Progress = None, *, links: Optional[npt.ArrayLike] = None,
                names: Optional[Sequence[str]] = None) -> RouteEmbedding:
    """``koebe route embed`` of a CSV file, or of node positions and links."""

class Mesh:
    """A mesh checked and built once, passed instead of ``V, F`` to many calls."""
    V: _F64
    F: _I64
    def __init__(self, V: npt.ArrayLike, F: npt.ArrayLike) -> None: ...

class Bff:
    """Boundary first flattening of one disk, its factorizations kept across flattenings."""
    def __init__(self, V: _MeshLike, F: Optional[npt.ArrayLike] = None) -> None: ...
    @property
    def factorizations(self) -> int:
        """Sparse Cholesky factorizations made at construction."""
    @property
    def boundary_loop(self) -> _I64:
        """The boundary vertices in loop order."""
    @property
    def boundary_curvatures(self) -> _F64:
        """Geodesic curvature at each boundary vertex, loop order."""
    def flatten(self, boundary: str = "free", corners: Optional[npt.ArrayLike] = None,
                points: Optional[npt.ArrayLike] = None, angles: Optional[_VertexRows] = None,
                scale_factors: Optional[npt.ArrayLike] = None,
                progress: Progress = None) -> MapResult:
        """One flattening on the kept factorizations."""
