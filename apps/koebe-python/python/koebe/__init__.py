"""Koebe: computational conformal geometry of triangle meshes, from Python.

Meshes are numpy arrays as in libigl and potpourri3d: vertices ``V`` an ``(n, 3)`` float64 array,
triangles ``F`` an ``(m, 3)`` integer array of 0-based vertex indices. Other dtypes and memory
orders are accepted and converted once. Each map takes the command line's options as keywords
(``koebe disk --method lscm`` is ``disk_map(V, F, method="lscm")``) and returns a ``MapResult``
whose ``report`` is the dictionary ``koebe ... --report`` writes (``input`` is ``None``).

Every call releases the GIL while the library works, so threads run maps in parallel. Failures
raise ``KoebeError`` (a ``ValueError``), or its subclasses ``BadInputError`` and
``TopologyError``, with the library's message naming the vertex, face or file at fault.
"""

from __future__ import annotations

import os
import warnings
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _arrays
from . import _native
from ._native import BadInputError, KoebeError, TopologyError
from ._results import (Distortion, ImageRegistration, MapResult, Registration, RemeshResult,
                       RepairResult, RouteEmbedding, RouteStudy, SphereRegistration)


class KoebeWarning(UserWarning):
    """A call went through with a caveat the command line prints as a warning (cones of
    curvature 0 after rounding, a layout that does not close around a target); the same
    sentences are in the result's ``warnings``."""

__version__ = "0.1.0"

__all__ = [
    "KoebeError",
    "BadInputError",
    "TopologyError",
    "KoebeWarning",
    "MapResult",
    "Distortion",
    "RepairResult",
    "Registration",
    "SphereRegistration",
    "ImageRegistration",
    "Bff",
    "Mesh",
    "read_mesh",
    "read_overlay",
    "write_mesh",
    "info",
    "repair",
    "disk_map",
    "sphere_map",
    "annulus_map",
    "rectangle_map",
    "circle_domain_map",
    "slit_map",
    "torus_map",
    "hyperbolic_map",
    "flatten",
    "ricci_flow",
    "distortion",
    "register",
    "resample_overlay",
    "register_images",
    "RemeshResult",
    "remesh",
    "quality",
    "RouteStudy",
    "RouteEmbedding",
    "route_simulate",
    "route_embed",
]

Progress = Optional[Callable[[str, float], Any]]
PathLike = Union[str, "os.PathLike[str]"]


# ---- files and meshes -------------------------------------------------------------------------


def read_mesh(path: PathLike, return_info: bool = False):
    """Reads a mesh file: OBJ, OFF, PLY, STL, GIfTI (``.surf.gii``) or a FreeSurfer surface,
    optionally gzip-compressed (``.gz``). Polygons are fan-triangulated.

    Returns ``(V, F)``; with ``return_info``, ``(V, F, info)`` where ``info`` holds ``uv`` (OBJ
    texture coordinates, one row per vertex, or ``None``), ``format``, ``source_faces``,
    ``polygons_triangulated`` and ``welded_vertices``. Raises ``BadInputError`` naming the file
    and line of a parse error, ``KoebeError`` when the file cannot be opened.
    """
    loaded = _native.read_mesh(os.fspath(path))
    V, F = loaded.pop("V"), loaded.pop("F")
    return (V, F, loaded) if return_info else (V, F)


def read_overlay(path: PathLike) -> np.ndarray:
    """Reads a per-vertex overlay (FreeSurfer curv, GIfTI shape/func, or text with one value a
    line) as a float64 array."""
    return _native.read_overlay(os.fspath(path))


def write_mesh(path: PathLike, V, F, uv=None) -> None:
    """Writes ``V``, ``F`` in the format the file name says (OBJ, OFF, PLY, GIfTI; ``.gz``
    compresses). ``uv`` (``(n, 2)``) is written as OBJ ``vt`` lines or PLY ``u``, ``v``. The file
    appears complete or not at all (written to a temporary name, then renamed)."""
    V, F = _arrays.vertices(V), _arrays.faces(F)
    uv = None if uv is None else _arrays.points(uv, 2, "uv")
    _native.write_mesh(os.fspath(path), V, F, uv)


def info(V, F=None) -> Dict[str, Any]:
    """Topology and validation findings of the mesh, with the keys of ``koebe info --json``:
    ``vertices``, ``faces``, ``edges``, ``boundary_loops``, ``components``,
    ``euler_characteristic``, ``genus`` (``None`` where undefined), ``orientable``, ``manifold``
    and ``problems`` (each ``{"kind", "message"}``). ``V`` may be a ``Mesh`` (then no ``F``)."""
    return _native.info(*_arrays_of(V, F))


def repair(V, F=None, weld: bool = True, weld_tolerance: Optional[float] = None,
           largest_component: bool = False) -> RepairResult:
    """``koebe repair``: welds coincident vertices (bitwise equal; within ``weld_tolerance`` times
    the bounding-box diagonal; or not at all with ``weld=False``), drops faces that repeat a
    vertex, degenerate and duplicate faces, orients consistently, removes unreferenced vertices,
    and with ``largest_component`` keeps only the largest component. Returns a ``RepairResult``
    with the new ``V``, ``F``, ``vertex_map`` and ``face_map`` (new index of each input vertex and
    face, -1 if removed) and ``report`` (counts and ``lines``, the sentences the CLI prints).
    ``V`` may be a ``Mesh`` (then no ``F``)."""
    out = _native.repair(*_arrays_of(V, F), weld, weld_tolerance, largest_component)
    return RepairResult(**out)


# ---- maps ------------------------------------------------------------------------------------


def _result(out: Dict[str, Any], V: np.ndarray, F: np.ndarray) -> MapResult:
    for message in out.get("warnings", []):
        warnings.warn(message, KoebeWarning, stacklevel=3)
    return MapResult(
        uv=out.get("uv"),
        points=out.get("points"),
        V=out.get("V", V),
        F=out.get("F", F),
        original_vertex=out.get("original_vertex"),
        report=out["report"],
        warnings=list(out.get("warnings", [])),
    )


def _mesh(V, F) -> Tuple[np.ndarray, np.ndarray]:
    return _arrays.vertices(V), _arrays.faces(F)


def _arrays_of(V, F) -> Tuple[np.ndarray, np.ndarray]:
    """The arrays of a ``Mesh`` given as ``V`` (with no ``F``), or ``V``, ``F`` converted."""
    if isinstance(V, Mesh):
        if F is not None:
            raise BadInputError("give a koebe.Mesh alone, or the arrays V and F, not a Mesh and F")
        return V.V, V.F
    if F is None:
        raise BadInputError("F is missing: give the arrays V and F, or a koebe.Mesh")
    return _mesh(V, F)


class Mesh:
    """A mesh checked and built once, to pass instead of ``V, F`` to many calls:
    ``mesh = koebe.Mesh(V, F)``, then ``koebe.disk_map(mesh, method="lscm")``,
    ``koebe.distortion(mesh, uv=uv)``, ``koebe.Bff(mesh)``, ... Every map given the arrays
    checks and copies them (shapes, index range, finite coordinates) on each call; a ``Mesh`` does
    it here, once, and its maps start from the built mesh (threads may share one).

    ``V`` and ``F`` are read-only copies of the arrays as the maps take them (``(n, 3)`` float64,
    ``(m, 3)`` int64), and the results' ``V``, ``F`` where a map does not cut the mesh. Raises
    ``BadInputError`` as a map would for bad arrays. Pickles as its arrays.
    """

    __slots__ = ("V", "F", "_native")

    def __init__(self, V, F):
        V, F = _mesh(V, F)
        self._native = _native.Mesh(V, F)
        self.V, self.F = _read_only(V), _read_only(F)

    def __reduce__(self):
        return (Mesh, (self.V, self.F))

    def __repr__(self) -> str:
        return f"Mesh({len(self.V)} vertices, {len(self.F)} faces)"


def _read_only(array: np.ndarray) -> np.ndarray:
    copy = array.copy()
    copy.flags.writeable = False
    return copy


def _map_mesh(V, F):
    """What the native maps take for ``V, F`` (a ``Mesh``'s native half and ``None``, or the
    converted arrays), then the arrays for the result."""
    if isinstance(V, Mesh):
        if F is not None:
            raise BadInputError("give a koebe.Mesh alone, or the arrays V and F, not a Mesh and F")
        return V._native, None, V.V, V.F
    if F is None:
        raise BadInputError("F is missing: give the arrays V and F, or a koebe.Mesh")
    V, F = _mesh(V, F)
    return V, F, V, F


def _boundary_args(boundary, corners, points, angles):
    """The disk boundary keywords as the native module takes them; ``polygon:FILE`` and
    ``angles:FILE`` read the command line's files (rows ``vertex x y`` / ``vertex degrees``)."""
    if isinstance(boundary, str) and ":" in boundary:
        kind, path = boundary.split(":", 1)
        rows = _read_rows(path, 3 if kind == "polygon" else 2)
        if kind == "polygon":
            corners, points = rows[:, 0], rows[:, 1:]
        elif kind == "angles":
            angles = rows
        boundary = kind
    if corners is not None:
        corners = _arrays.index_list(corners, "corners")
    if points is not None:
        points = _arrays.points(points, 2, "points")
    if angles is not None:
        angles = _arrays.vertex_rows(angles, 2, "angles")
    return boundary, corners, points, angles


def _read_rows(path: str, columns: int) -> np.ndarray:
    try:
        rows = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError) as err:
        raise BadInputError(f"{path}: {err}") from None
    if rows.size and rows.shape[1] != columns:
        raise BadInputError(f"{path}: expected {columns} numbers a line, found {rows.shape[1]}")
    return rows.reshape(-1, columns)


def disk_map(V, F=None, method: str = "bff", boundary: Optional[str] = None, corners=None,
             points=None, angles=None, progress: Progress = None) -> MapResult:
    """``koebe disk``: conformal (or harmonic) map of a topological disk into the plane.

    ``method``: ``tutte``, ``harmonic`` (boundary on the unit circle), ``lscm`` (two pinned
    vertices), ``scp`` (spectral) or ``bff`` (boundary first flattening, Sawhney and Crane 2017).
    ``boundary`` (BFF's choice; default the method's own): ``free`` (minimal area distortion),
    ``disk``, ``polygon`` (``corners``: boundary vertices in loop order, ``points``: their images,
    counter-clockwise), ``angles`` (``angles``: ``{vertex: exterior angle in degrees}`` or rows
    ``(vertex, degrees)``, summing to 360), or the CLI's ``polygon:FILE`` / ``angles:FILE``.

    Returns a ``MapResult`` with ``uv`` (``(n, 2)``) and the report of ``koebe disk --report``.
    Raises ``TopologyError`` unless the mesh is a disk, ``BadInputError`` for bad arrays, a
    boundary the method does not support, or angles that do not sum to 360 degrees.
    """
    v, f, V, F = _map_mesh(V, F)
    boundary, corners, points, angles = _boundary_args(boundary, corners, points, angles)
    return _result(_native.disk_map(v, f, method, boundary, corners, points, angles, progress), V, F)


def sphere_map(V, F=None, refine: str = "conformal", center: str = "area", landmarks=None,
               progress: Progress = None) -> MapResult:
    """``koebe sphere``: conformal map of a closed genus-0 surface onto the unit sphere.

    ``refine``: ``none`` (the linear map), ``conformal`` (harmonic energy descent) or ``angles``;
    ``center``: ``area`` (Mobius-normalize the area centroid to the origin) or ``none``;
    ``landmarks``: ``{vertex: (x, y, z)}``, rows ``(vertex, x, y, z)`` or the CLI's file.
    Returns a ``MapResult`` with ``points`` (``(n, 3)`` unit vectors).
    """
    v, f, V, F = _map_mesh(V, F)
    if isinstance(landmarks, (str, os.PathLike)):
        landmarks = _read_rows(os.fspath(landmarks), 4)
    if landmarks is not None:
        landmarks = _arrays.vertex_rows(landmarks, 4, "landmarks")
    return _result(_native.sphere_map(v, f, refine, center, landmarks, progress), V, F)


def annulus_map(V, F=None, outer_loop: Optional[int] = None, progress: Progress = None) -> MapResult:
    """``koebe annulus``: a genus-0 surface with two boundary loops onto ``{r < |z| < 1}``;
    ``outer_loop`` (0 or 1, as ``info`` numbers loops) goes to the unit circle (default: the
    longer). The report gives ``modulus`` ``(1/2 pi) log(1/r)`` and ``inner_radius``."""
    v, f, V, F = _map_mesh(V, F)
    return _result(_native.annulus_map(v, f, outer_loop, progress), V, F)


def rectangle_map(V, F=None, corners=None, tube: bool = False, progress: Progress = None) -> MapResult:
    """``koebe rectangle``: a disk with four boundary ``corners`` ``[a, b, c, d]`` (loop order,
    ``(a, b)`` to the bottom; also ``"a,b,c,d"``, or ``"auto"``: the four boundary vertices nearest
    to equal arc length along the boundary, as ``--corners auto``) onto ``[0, 1] x [0, module]``, or with
    ``tube=True`` a genus-0 surface with two loops cut along its shortest seam and re-cut straight
    (the result's ``V``, ``F`` are the re-cut mesh)."""
    v, f, V, F = _map_mesh(V, F)
    auto = isinstance(corners, str) and corners == "auto"
    if auto:
        corners = None
    elif isinstance(corners, str):
        try:
            corners = [int(c) for c in corners.split(",")]
        except ValueError:
            raise BadInputError(f"corners: '{corners}' is not a,b,c,d or auto") from None
    if corners is not None:
        corners = _arrays.index_list(corners, "corners")
    return _result(_native.rectangle_map(v, f, corners, tube, auto_corners=auto, progress=progress),
                   V, F)


def circle_domain_map(V, F=None, outer_loop: Optional[int] = None, progress: Progress = None) -> MapResult:
    """``koebe circle-domain``: a genus-0 surface with several boundary loops onto the unit disk
    minus round disks (Koebe's iteration); the report lists ``circles`` and the circularity
    error per step."""
    v, f, V, F = _map_mesh(V, F)
    return _result(_native.circle_domain_map(v, f, outer_loop, progress), V, F)


def slit_map(V, F=None, kind: Optional[str] = None, outer_loop: Optional[int] = None, inner_loop: Optional[int] = None,
             progress: Progress = None) -> MapResult:
    """``koebe slit``: ``kind="circular"`` (an annulus minus concentric circular slits) or
    ``"parallel"`` (a rectangle minus vertical slits, on the surface cut along a seam: the
    result's ``V``, ``F`` and ``original_vertex`` are the cut mesh). ``kind`` must be given, as
    ``--kind`` must."""
    if kind is None:
        raise BadInputError("kind is missing: 'circular' or 'parallel'")
    v, f, V, F = _map_mesh(V, F)
    return _result(_native.slit_map(v, f, kind, outer_loop, inner_loop, progress), V, F)


def torus_map(V, F=None, domain: str = "cut", progress: Progress = None) -> MapResult:
    """``koebe torus``: a closed genus-1 surface onto its flat torus ``C / (Z + tau Z)``; ``uv``
    on the cut mesh (``domain="cut"``, with ``original_vertex``) or on the mesh re-cut to the
    parallelogram of 1 and tau (``"parallelogram"``). The report gives ``tau``."""
    v, f, V, F = _map_mesh(V, F)
    return _result(_native.torus_map(v, f, domain, progress), V, F)


def hyperbolic_map(V, F=None, progress: Progress = None) -> MapResult:
    """``koebe hyperbolic``: a closed surface of genus >= 2 onto its fundamental polygon in the
    Poincare disk (``uv`` on the cut mesh); the report gives the Fuchsian generators (SU(1,1)
    matrices), the hyperbolic area ``4 pi (g - 1)`` and the relation error."""
    v, f, V, F = _map_mesh(V, F)
    return _result(_native.hyperbolic_map(v, f, progress), V, F)


def flatten(V, F=None, cones="none", quarter_turns: bool = False, progress: Progress = None) -> MapResult:
    """``koebe flatten``: a flat metric with few cone singularities by CETM (Springborn,
    Schroder and Pinkall 2008), cut through the cones and laid out on the input faces.

    ``cones``: ``"none"`` (a disk flattened with its boundary free, minimal area distortion; a
    torus onto its flat torus), ``"auto:N"`` (N cones placed greedily where the flattening
    stretches most), a cone file of the CLI (lines ``VERTEX CURVATURE``), or the cones
    themselves as ``{vertex: curvature}`` or rows ``(vertex, curvature)`` (radians,
    ``2 pi - cone angle``; on a closed genus-0 surface they sum to ``4 pi``).
    ``quarter_turns`` rounds the curvatures of ``auto`` cones to multiples of ``pi / 2``.

    Returns a ``MapResult`` with ``uv`` on the cut mesh ``V``, ``F`` (``original_vertex`` maps
    its vertices to the input's) and the report of ``koebe flatten --report``; a cone given as
    rows or a dictionary is reported as ``cone_placement: "file"``, as the CLI's file is.
    Raises ``TopologyError`` for a surface that is no disk, sphere or torus, ``BadInputError``
    for bad cones (a sphere without cones, curvatures that break Gauss-Bonnet).
    """
    v, f, V, F = _map_mesh(V, F)
    rows = None
    if isinstance(cones, os.PathLike):
        cones = os.fspath(cones)
    if not isinstance(cones, str):
        rows, cones = _arrays.vertex_rows(cones, 2, "cones"), None
    return _result(_native.flatten(v, f, cones, rows, quarter_turns, progress), V, F)


def ricci_flow(V, F=None, target="flat", flow: str = "yamabe", scheme: str = "tangency",
               progress: Progress = None) -> MapResult:
    """``koebe ricci``: a discrete curvature flow to a prescribed curvature, laid out.

    ``target``: ``"flat"`` (a disk with its boundary scale fixed, or a torus), ``"sphere"`` (a
    closed genus-0 surface onto the unit sphere), ``"hyperbolic"`` (genus >= 2, curvature -1,
    laid out in the Poincare disk), a curvature file of the CLI, or one target curvature per
    vertex as an array (Gaussian curvature inside, geodesic on the boundary; summing to
    ``2 pi chi``). ``flow``: ``"yamabe"`` (vertex scaling with intrinsic Delaunay flips,
    Springborn, Schroder and Pinkall 2008; Bobenko, Pinkall and Springborn 2015 for the
    hyperbolic target) or ``"packing"`` (circle packing Ricci flow, Chow and Luo 2003) with
    ``scheme`` ``"tangency"``, ``"thurston"`` or ``"inversive"``.

    Returns a ``MapResult``: ``uv`` on the cut mesh ``V``, ``F`` (``original_vertex``), or
    ``points`` on the unit sphere for the sphere target; the report of ``koebe ricci --report``
    (a target array is reported as ``target: "file"``). Raises ``TopologyError`` naming the
    surface when the target does not fit it, ``KoebeError`` when a packing flow does not
    converge.
    """
    v, f, V, F = _map_mesh(V, F)
    curvatures = None
    if isinstance(target, os.PathLike):
        target = os.fspath(target)
    if not isinstance(target, str):
        values = np.asarray(target).reshape(-1, 1)
        curvatures, target = np.ascontiguousarray(_arrays.points(values, 1, "curvatures")[:, 0]), None
    return _result(_native.ricci_flow(v, f, target, curvatures, flow, scheme, progress), V, F)


def distortion(V, F=None, uv=None) -> Distortion:
    """Distortion of any planar map ``uv`` (``(n, 2)``, e.g. from libigl) of the mesh ``V``, ``F``
    (or of a ``Mesh``: ``distortion(mesh, uv=uv)``): the summary of the map reports (``report``)
    and per-face ``qc_distortion``, ``beltrami_abs``, ``log_area_ratio``, ``flipped`` and
    per-corner ``angle_error_deg``."""
    if uv is None:
        raise BadInputError("uv is missing: give the planar map, one (u, v) row per vertex")
    v, f, _, _ = _map_mesh(V, F)
    return Distortion(**_native.distortion(v, f, _arrays.points(uv, 2, "uv")))


# ---- registration ----------------------------------------------------------------------------


def _leading_surfaces(slots, names):
    """The surfaces named ``names`` from a call's leading positional ``slots`` (``V, F,
    target_V, ...``), as the native calls take them: each a ``Mesh`` (its native half, ``None``),
    which takes one slot, so that the arguments after it move up, or the arrays ``V``, ``F`` in
    two slots (converted). Returns them and the values of the slots left over, in order, with
    the empty (``None``) ones dropped."""
    slots = list(slots)
    surfaces = []
    for name in names:
        if not slots or slots[0] is None:
            raise BadInputError(f"the {name} surface is missing: give a koebe.Mesh or the arrays V, F")
        first = slots.pop(0)
        if isinstance(first, Mesh):
            surfaces.append((first._native, None))
            if slots and slots[0] is None:
                slots.pop(0)  # a Mesh given with its F left out, as in register(mesh, None, ...)
        elif not slots or slots[0] is None or isinstance(slots[0], Mesh):
            raise BadInputError(f"the {name} surface's F is missing: give a koebe.Mesh, or the "
                                f"arrays V and F")
        else:
            surfaces.append(_mesh(first, slots.pop(0)))
    return surfaces, [s for s in slots if s is not None]


def register(V, F=None, target_V=None, target_F=None, landmarks=None, prior: str = "spline",
             identity_truth: bool = False, domain: str = "disk", curves=None, feature=None,
             progress: Progress = None):
    """``koebe register``: landmark registration of the source surface ``V``, ``F`` onto
    ``target_V``, ``target_F`` through a canonical domain. Either surface may be a ``Mesh``
    instead of its two arrays, the arguments after it moving up:
    ``register(source, target, landmarks)`` with ``source = koebe.Mesh(V, F)`` and ``target =
    koebe.Mesh(target_V, target_F)`` (then the options by keyword).

    ``domain="disk"`` (two disk-like surfaces, Lui, Lam, Yau and Gu 2014): both surfaces mapped
    conformally onto the disk, the target's disk moved by the disk automorphism that best matches
    the landmarks, then a map of the disk onto itself taking every source landmark exactly onto
    its target landmark, and each source vertex carried onto the target surface; returns a
    ``Registration``. ``domain="sphere"`` (two closed genus-0 surfaces, cortices): the same
    through their conformal sphere maps, with landmark ``curves`` (pairs ``(source polyline,
    target polyline)`` of vertex indices, each at least two vertices, as ``--curves``) and
    ``feature`` (a pair ``(source values, target values)``, one per vertex, matched by an
    intensity term, as ``--feature``); returns a ``SphereRegistration``.

    ``landmarks``: rows ``(source vertex, target vertex)`` (at least three, interior vertices) or
    a ``{source vertex: target vertex}`` mapping. ``prior``: ``spline`` (the thin-plate spline
    through the landmarks made a homeomorphism by the Beltrami solver) or ``teichmuller`` (the
    map of least largest angle distortion). ``identity_truth``: vertex ``i`` of the source is
    known to correspond to vertex ``i`` of the target, and the report measures the errors.
    ``progress`` hears ``"iteration"`` after each quasiconformal iteration, and the maps' own
    steps.

    The report has the keys of ``koebe register --report`` (``source`` and ``target`` are
    ``None``).
    """
    (source, target), moved = _leading_surfaces([V, F, target_V, target_F], ("source", "target"))
    if moved:
        if landmarks is not None or len(moved) > 1:
            raise BadInputError("after a koebe.Mesh the arguments move up: register(source, "
                                "target, landmarks), with prior and the other options by keyword")
        landmarks = moved[0]
    if landmarks is None:
        landmarks = np.zeros((0, 2), dtype=np.int64)
    if isinstance(landmarks, dict):
        landmarks = [[a, b] for a, b in landmarks.items()]
    landmarks = np.asarray(landmarks)
    if landmarks.size == 0:
        landmarks = landmarks.reshape(0, 2)
    pairs = _arrays.faces(landmarks, "landmarks", columns=2)
    if curves is not None:
        curves = [(_arrays.index_list(s, f"curves[{k}] source"),
                   _arrays.index_list(t, f"curves[{k}] target")) for k, (s, t) in enumerate(curves)]
    if feature is not None:
        source_values, target_values = feature
        feature = (_arrays.values(source_values, "source feature"),
                   _arrays.values(target_values, "target feature"))
    out = _native.register(*source, *target, pairs, prior, identity_truth, domain, curves,
                           feature, progress)
    mu = out.pop("mu")
    kind = SphereRegistration if "sphere_map" in out else Registration
    return kind(mu=mu[:, 0] + 1j * mu[:, 1], **out)


def resample_overlay(target_V, target_F=None, overlay=None, registration=None) -> np.ndarray:
    """A per-vertex overlay of the target (one value per target vertex) carried onto the source
    through ``registration`` (``koebe register --resample``): one value per source vertex. The
    target may be a ``Mesh``: ``resample_overlay(target, overlay, registration)``."""
    (target,), moved = _leading_surfaces([target_V, target_F, overlay, registration], ("target",))
    if len(moved) != 2:
        raise BadInputError("give the overlay (one value per target vertex) and the registration")
    overlay, registration = moved
    return _native.resample_overlay(*target, _arrays.values(overlay, "overlay"),
                                    _arrays.index_array(registration.faces, "registration.faces"),
                                    _arrays.points(registration.barycentric, 3,
                                                   "registration.barycentric"))


def _grey(image, what: str) -> np.ndarray:
    """A 2-D image as float64 grey values: integer images scaled by their dtype's largest value
    (``uint8`` by 255, ``uint16`` by 65535), floats as they are; ``(h, w, 3)`` or ``(h, w, 4)``
    colour as its Rec. 709 luminance, as the command line reads RGB files."""
    array = _arrays._as_array(image, what)
    scale = float(np.iinfo(array.dtype).max) if array.dtype.kind in "iu" else 1.0
    values = array.astype(np.float64) / scale
    if values.ndim == 3 and values.shape[2] in (3, 4):
        values = values[:, :, :3] @ np.array([0.2126, 0.7152, 0.0722])
    if values.ndim != 2:
        raise BadInputError(f"{what} must have shape (height, width) or (height, width, 3); "
                            f"got {array.shape}")
    return np.ascontiguousarray(values)


def register_images(moving, fixed, landmarks=None, mesh_cells: int = 256, levels: int = 6,
                    iterations: int = 60, max_modulus: float = 0.9) -> ImageRegistration:
    """``koebe register-images``: landmark and intensity quasiconformal registration of the grey
    image ``moving`` onto ``fixed`` (arrays of one shape ``(height, width)``; ``uint8`` and
    ``uint16`` scaled to ``[0, 1]``, floats taken as they are, RGB as its luminance), coarse to
    fine on a triangulated grid (Lam and Lui 2014, QCIR).

    ``landmarks``: a pair ``(moving_points, fixed_points)`` of ``(k, 2)`` arrays of pixel points
    ``x y`` (column then row, pixel centres at whole numbers), the k-th moving point matched
    exactly to the k-th fixed point. The other keywords are the command line's flags.

    Returns an ``ImageRegistration`` whose ``report`` has the keys of ``koebe register-images
    --report`` (``moving`` and ``fixed`` are ``None``).
    """
    moving_values = _grey(moving, "moving")
    fixed_values = _grey(fixed, "fixed")
    if landmarks is None:
        moving_points = fixed_points = np.zeros((0, 2))
    else:
        try:
            moving_points, fixed_points = landmarks
        except (TypeError, ValueError):
            raise BadInputError("landmarks must be a pair (moving_points, fixed_points) of "
                                "(k, 2) arrays") from None
        moving_points, fixed_points = (
            _arrays.points(np.reshape(p, (-1, 2)) if np.size(p) == 0 else p, 2, name)
            for p, name in ((moving_points, "moving landmarks"), (fixed_points, "fixed landmarks")))
    out = _native.register_images(moving_values, fixed_values, moving_points, fixed_points,
                                  mesh_cells, levels, iterations, max_modulus)
    mu = out.pop("mu")
    return ImageRegistration(mu=mu[:, 0] + 1j * mu[:, 1], **out)


# ---- remeshing -------------------------------------------------------------------------------


def remesh(V, F=None, target_vertices: Optional[int] = None, edge_length: Optional[float] = None,
           adaptive: float = 0.0, sampling: str = "sizing", min_angle: float = 30.0,
           max_deviation: Optional[float] = None, features: Optional[float] = None,
           keep_boundary: bool = False, progress: Progress = None) -> RemeshResult:
    """``koebe remesh``: the surface remeshed on its conformal parameter domain (a disk whole, a
    closed genus-0 surface as two hemispheres of its sphere map, other surfaces through their cut
    graph), by constrained Delaunay refinement with sizes from the conformal factor and the
    curvature, lifted back onto the input and improved by flips and smoothing.

    Give ``target_vertices`` (about this many output vertices) or ``edge_length`` (in the
    mesh's units). ``adaptive`` (``C >= 0``) grades the size by the curvature as ``sampling``
    says: ``"sizing"`` (edge length ``h / sqrt(1 + C kappa / mean kappa)``, reached by
    splitting) or ``"transport"`` (sampled uniformly on the optimal transport map of each chart
    that takes the measure area + ``C |K|`` to the uniform one, so the vertex density follows
    that measure). ``min_angle``: the smallest angle to reach, degrees (at most 30);
    ``max_deviation``: also split faces farther than this percentage of the bounding-box
    diagonal from the surface; ``features``: input edges whose faces' normals differ by more
    than this many degrees stay output edges, and sharper boundary corners stay vertices;
    ``keep_boundary`` keeps every input boundary vertex.

    Returns a ``RemeshResult`` (the new ``V``, ``F``, each new vertex's input face and
    barycentric weights, its domain ``uv``) whose report has the keys of ``koebe remesh
    --report``: the quality of the output against the input, ``seconds`` and ``remesh``.
    ``V`` may be a ``Mesh`` (then no ``F``).
    """
    V, F = _arrays_of(V, F)
    out = _native.remesh(V, F, target_vertices, edge_length, float(adaptive), sampling,
                         float(min_angle), None if max_deviation is None else float(max_deviation),
                         None if features is None else float(features), keep_boundary, progress)
    return RemeshResult(**out)


def quality(V, F=None, reference_V=None, reference_F=None) -> Dict[str, Any]:
    """``koebe quality --json``: the mesh's smallest angle, share of angles below 30 degrees,
    shape quality ``Q`` (min and mean), share of valence-6 interior vertices, degenerate faces,
    genus and boundary loops; with a reference mesh of the same surface also the Hausdorff
    distance (percent of the diagonal), the normal deviation (mean, max) and flipped faces.
    ``V`` and ``reference_V`` may be ``Mesh`` objects (then no ``F``, ``reference_F``)."""
    V, F = _arrays_of(V, F)
    if reference_V is not None:
        reference_V, reference_F = _arrays_of(reference_V, reference_F)
    elif reference_F is not None:
        raise BadInputError("give both reference_V and reference_F, or neither")
    return _native.quality(V, F, reference_V, reference_F)


# ---- routing --------------------------------------------------------------------------------


def route_simulate(field, nodes: int = 1000, radius: float = 1.0, model: str = "udg",
                   deployment: str = "uniform", seed: int = 1, pairs: int = 1000,
                   reflections: int = 2, progress: Progress = None, *, holes=()) -> RouteStudy:
    """``koebe route simulate``: a sensor-network routing study in a field: the file ``field``
    (GeoJSON, or the text format: ``outer`` then ``X Y`` lines, each ``hole`` then its lines), or
    the polygon ``field`` itself (``(k, 2)`` corners, any orientation, the first not repeated)
    minus the polygons ``holes``. Deploys ``nodes`` nodes (``deployment``: ``uniform`` or
    ``grid:JITTER``, seeded by ``seed``), links them by the radio ``model`` (``udg``, or
    ``quasi:ALPHA:P``) of range ``radius``, triangulates the network, computes virtual coordinates
    (the circle-domain map of the surface; Sarkar, Yin, Gao, Luo and Gu 2009) and routes ``pairs``
    packets by greedy on true positions, GPSR, greedy on virtual coordinates and greedy through
    ``reflections`` levels of reflections in the hole circles and the outer circle.

    Returns a ``RouteStudy``; its report is the one ``koebe route simulate --report`` writes
    (``field`` is the path as given; a polygon field has none). Raises ``BadInputError`` naming the
    polygon that crosses itself or another, or a hole outside the field.
    """
    if isinstance(field, (str, os.PathLike)):
        if len(holes):
            raise BadInputError("holes go with a polygon field; a field file lists its own holes")
        path, outer, rings = os.fspath(field), None, []
    else:
        path = None
        outer = _arrays.points(field, 2, "field")
        rings = [_arrays.points(h, 2, f"holes[{k}]") for k, h in enumerate(holes)]
    out = _native.route_simulate(path, outer, rings, int(nodes), float(radius), model, deployment,
                                 int(seed), int(pairs), int(reflections), progress)
    return RouteStudy(**out)


def route_embed(network, packing: bool = False, progress: Progress = None, *, links=None,
                names: Optional[Sequence[str]] = None) -> RouteEmbedding:
    """``koebe route embed``: virtual coordinates of a network: the CSV file ``network``
    (``NAME,X,Y`` node records and ``A,B`` link records), or the nodes at the positions
    ``network`` (``(n, 2)``) joined by ``links`` (``(m, 2)`` node indices, e.g. a networkx
    graph's ``list(G.edges)``), named ``names`` (default ``"0"``, ``"1"``, ...). The embedding is
    the circle-domain map of the network's triangulated surface, or with ``packing`` its flat
    circle packing (Euclidean, flat inside, each hole closed by a cone node), scaled into the unit
    disk so that its farthest circle touches the unit circle. (``koebe route embed --packing
    maximal|sphere`` gives the maximal and the sphere packings; they are not in the package yet.)

    Returns a ``RouteEmbedding``; its report is the one ``koebe route embed --report`` writes
    (``input`` is the path as given, ``None`` for arrays). Raises ``BadInputError`` for a link
    to a node that does not exist, a non-finite position or a name given twice.
    """
    if isinstance(network, (str, os.PathLike)):
        if links is not None or names is not None:
            raise BadInputError("links and names go with node positions; a CSV file has its own")
        return RouteEmbedding(**_native.route_embed(os.fspath(network), None, None, None,
                                                    bool(packing), progress))
    if links is None:
        raise BadInputError("links is missing: give the (m, 2) node index pairs of the links")
    positions = _arrays.points(network, 2, "positions")
    edges = _arrays.faces(links, "links", columns=2)
    labels = None if names is None else [str(name) for name in names]
    return RouteEmbedding(**_native.route_embed(None, positions, edges, labels, bool(packing),
                                                progress))


class Bff:
    """Boundary first flattening of one disk that keeps its factorizations: build once, then
    ``flatten`` with as many boundary conditions as needed (geometry-central's ``BFF``).

    ``factorizations`` counts the sparse Cholesky factorizations made (1 or 2, at construction);
    it does not grow with ``flatten``, and each report's ``solve.factorizations`` says so.
    """

    def __init__(self, V, F=None):
        v, f, self._V, self._F = _map_mesh(V, F)
        self._native = _native.Bff(v, f)

    @property
    def factorizations(self) -> int:
        """Sparse Cholesky factorizations made at construction (1 or 2); ``flatten`` adds none."""
        return self._native.factorizations

    @property
    def boundary_loop(self) -> np.ndarray:
        """The boundary vertices in loop order (surface on the left)."""
        return self._native.boundary_loop

    @property
    def boundary_curvatures(self) -> np.ndarray:
        """Geodesic curvature ``pi - angle sum`` at each boundary vertex, loop order, radians."""
        return self._native.boundary_curvatures

    def flatten(self, boundary: str = "free", corners=None, points=None, angles=None,
                scale_factors=None, progress: Progress = None) -> MapResult:
        """One flattening on the kept factorizations. ``boundary``: ``free``, ``disk``,
        ``polygon`` (``corners``, ``points``), ``angles`` (degrees, as ``disk_map``) or
        ``scale_factors`` (``scale_factors``: the log scale ``u`` at each vertex of
        ``boundary_loop``; zero is ``free``).

        Where an interior edge divides a side of the polygon, of the angles' corners or (for
        ``disk``) of the circle, the flattening is ``disk_map``'s, on the mesh with those edges
        split, as ``koebe disk`` flattens it: it makes factorizations of its own (the report's
        ``solve.factorizations``) and the result's ``V``, ``F`` are the split mesh."""
        boundary, corners, points, angles = _boundary_args(boundary, corners, points, angles)
        if scale_factors is not None:
            scale_factors = np.ascontiguousarray(
                _arrays.points(np.asarray(scale_factors).reshape(-1, 1), 1, "scale_factors")[:, 0])
        out = self._native.flatten(boundary, corners, points, angles, scale_factors, progress)
        return _result(out, self._V, self._F)
