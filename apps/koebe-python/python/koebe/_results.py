"""Result objects: plain data (numpy arrays and dictionaries) that pickle, copy and compare."""

from __future__ import annotations

from dataclasses import dataclass, field
import typing
from typing import Dict, List, Optional

import numpy as np


@dataclass(eq=False)
class _Result:
    """What every result holds: ``report``, the dictionary the command's ``--report`` writes.
    Results are plain data: they pickle and copy, and compare by identity (``eq=False``: numpy
    arrays have no single truth value)."""

    # typing.Any by its module: on CPython 3.9 `Any` is no class, which stubtest refuses as a
    # name of this module.
    report: Dict[str, typing.Any]


@dataclass(eq=False)
class _OnMesh(_Result):
    """A result with a mesh: vertices ``V`` (``(n, 3)`` float64), triangles ``F`` (``(m, 3)``
    int64)."""

    V: np.ndarray
    F: np.ndarray


@dataclass(eq=False)
class _OnFaces(_Result):
    """A result placing points on another mesh: per point the ``faces`` index (``(n,)``) of the
    triangle holding it and its ``barycentric`` weights there (``(n, 3)``, one per corner)."""

    faces: np.ndarray
    barycentric: np.ndarray


@dataclass(eq=False)
class _SurfaceRegistration(_OnFaces):
    """What the registrations of surfaces share: ``points`` (``(n, 3)``, each source vertex's
    image on the target, in target face ``faces`` at weights ``barycentric``), ``mu`` (complex
    Beltrami coefficient per source face) and ``baseline_points`` (the thin-plate spline
    baseline's images on the target)."""

    points: np.ndarray
    mu: np.ndarray
    baseline_points: np.ndarray


@dataclass(eq=False)
class MapResult(_OnMesh):
    """What a map returns.

    - ``uv``: ``(k, 2)`` float64 coordinates in the plane or the Poincare disk (``None`` for a
      sphere map);
    - ``points``: ``(k, 3)`` unit vectors of a sphere map (``None`` otherwise);
    - ``V``, ``F``: the mesh the coordinates belong to: the input, or the cut (re-cut) mesh of
      maps that cut the surface open (torus, hyperbolic, parallel slit, tube);
    - ``original_vertex``: for a cut mesh, the input vertex each of its vertices copies;
    - ``report``: the dictionary ``koebe <command> --report`` writes;
    - ``warnings``: the warnings the command line prints for the same call (also issued as
      ``koebe.KoebeWarning``).
    """

    uv: Optional[np.ndarray]
    points: Optional[np.ndarray]
    original_vertex: Optional[np.ndarray]
    warnings: List[str] = field(default_factory=list)

    def __repr__(self) -> str:
        name = self.report.get("method") or self.report.get("map") or "map"
        coords = self.uv if self.uv is not None else self.points
        shape = None if coords is None else coords.shape
        return (f"MapResult({name}, coordinates {shape}, mesh {self.V.shape[0]} vertices "
                f"{self.F.shape[0]} faces, flipped_faces={self.report.get('flipped_faces')})")


@dataclass(eq=False)
class Distortion(_Result):
    """Distortion of a planar map: ``report`` (the summary keys of the map reports) and per-face
    ``qc_distortion``, ``beltrami_abs``, ``log_area_ratio`` (``(m,)``), ``flipped`` (``(m,)``
    bool) and per-corner ``angle_error_deg`` (``(m, 3)``, degrees)."""

    qc_distortion: np.ndarray
    beltrami_abs: np.ndarray
    log_area_ratio: np.ndarray
    angle_error_deg: np.ndarray
    flipped: np.ndarray


@dataclass(eq=False)
class RepairResult(_OnMesh):
    """A repaired mesh ``V``, ``F``; ``vertex_map`` / ``face_map`` give the new index of each input
    vertex / face (-1 if removed); ``report`` counts what changed (``lines``: the CLI's
    sentences)."""

    vertex_map: np.ndarray
    face_map: np.ndarray


@dataclass(eq=False)
class Registration(_SurfaceRegistration):
    """A registration of a source surface onto a target (``koebe.register``).

    - ``points``: ``(n, 3)``, each source vertex's image on the target surface;
    - ``faces``, ``barycentric``: ``(n,)`` target face and ``(n, 3)`` weights of its corners
      holding that image (the CSV correspondence of ``koebe register``);
    - ``source_disk`` (``(n, 2)``), ``target_disk`` (the target's disk map after the alignment),
      ``disk_map`` (the image of each source vertex in the target's disk);
    - ``mu``: ``(m,)`` complex Beltrami coefficient of the map between the disks per source face;
    - ``baseline_points``: the thin-plate spline baseline's images on the target;
    - ``report``: the dictionary ``koebe register --report`` writes.
    """

    source_disk: np.ndarray
    target_disk: np.ndarray
    disk_map: np.ndarray


@dataclass(eq=False)
class SphereRegistration(_SurfaceRegistration):
    """A registration of a closed genus-0 source surface onto a target through the unit sphere
    (``koebe.register(..., domain="sphere")``).

    - ``points``, ``faces``, ``barycentric``, ``mu``, ``baseline_points``, ``report``: as in
      ``Registration`` (``mu`` per source face in the chart, 0 in the cap around the pole);
    - ``source_sphere`` (``(n, 3)``): the source's conformal sphere map; ``target_sphere``: the
      target's after the Mobius alignment; ``sphere_map``: the image of each source vertex on the
      target's sphere.
    """

    source_sphere: np.ndarray
    target_sphere: np.ndarray
    sphere_map: np.ndarray


@dataclass(eq=False)
class ImageRegistration(_Result):
    """A registration of a moving grey image onto a fixed one (``koebe.register_images``).

    - ``warped``: ``(height, width)`` float64, the moving image warped onto the fixed one;
    - ``field``: ``(height, width, 2)`` displacement per fixed pixel (``dx``, ``dy``): pixel
      ``(x, y)`` of ``warped`` is the moving image at ``(x + dx, y + dy)`` (``--field``);
    - ``mu_modulus``: ``(height, width)``, ``|mu|`` of the map at each fixed pixel;
    - ``points``, ``triangles``: the finest grid over the fixed image; ``map``: each grid
      vertex's image in the moving image; ``mu``: ``(m,)`` complex Beltrami coefficient per face;
    - ``report``: the dictionary ``koebe register-images --report`` writes.
    """

    warped: np.ndarray
    field: np.ndarray
    mu_modulus: np.ndarray
    points: np.ndarray
    triangles: np.ndarray
    map: np.ndarray
    mu: np.ndarray


@dataclass(eq=False)
class RouteStudy(_OnMesh):
    """A routing study (``koebe.route_simulate``).

    - ``positions``: ``(N, 2)`` node positions; ``virtual_positions``: their virtual coordinates
      (NaN for nodes off the network's surface);
    - ``V``, ``F``: the network's triangulated surface (``z = 0``), ``node_of_vertex`` its nodes;
    - ``report``: the dictionary ``koebe route simulate --report`` writes (per method
      ``delivery_rate``, ``stretch_mean``, ``stretch_max``, ``load_max``, ``load_mean``).
    """

    positions: np.ndarray
    virtual_positions: np.ndarray
    node_of_vertex: np.ndarray


@dataclass(eq=False)
class RouteEmbedding(_OnMesh):
    """A network's embedding (``koebe.route_embed``): ``names`` of its nodes, its triangulated
    surface ``V``, ``F`` with ``node_of_vertex``, per surface vertex ``uv`` (virtual coordinates,
    or the circle centers of a packing, with their ``radii``), and ``report`` (``koebe route embed
    --report``)."""

    names: List[str]
    node_of_vertex: np.ndarray
    uv: np.ndarray
    radii: Optional[np.ndarray] = None


@dataclass(eq=False)
class RemeshResult(_OnMesh, _OnFaces):
    """A remeshed surface (``koebe.remesh``).

    - ``V``, ``F``: the new mesh;
    - ``faces``, ``barycentric``: ``(n,)`` input face and ``(n, 3)`` weights of its corners
      holding each new vertex (to carry per-vertex data over: ``(W * data[F_in[faces]]).sum(1)``);
    - ``uv``: ``(n, 2)`` each new vertex in its chart's parameter domain;
    - ``report``: the dictionary ``koebe remesh --report`` writes.
    """

    uv: np.ndarray

