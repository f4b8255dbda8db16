"""Objects from triangle meshes (STL/OBJ/PLY), split into convex parts for collision.

MuJoCo collides meshes through their convex hulls, so a non-convex part (a bracket, a
mug) is decomposed with CoACD into convex pieces, each a ``Shape(kind="mesh")``. trimesh
and coacd are imported here, inside the functions, so ``simplehands.geometry`` stays
numpy/scipy at import time.

Meshes as scanned or exported from CAD are accepted: duplicate vertices are merged,
degenerate and repeated triangles dropped, holes filled and normals made outward
(trimesh); a surface that still is not closed is decomposed as it is (CoACD remeshes
it into a manifold first) and its solid taken as the union of the convex pieces, with
a :class:`~simplehands.errors.SimpleHandsWarning`. ``scale`` converts the file's unit
(0.001 for millimetres). Decompositions are cached on disk
(:mod:`simplehands.geometry.mesh_cache`), so only the first use of a part pays.

A mesh's symmetry group is taken to be the identity: detecting it from a triangulation
is not attempted. That is the safe side: symmetric-equivalent poses then look distinct
(a localizer may report more pose classes than there are), but distinct poses are never
merged.
"""

from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError, check_positive
from simplehands.geometry.materials import PLASTIC_DENSITY
from simplehands.geometry.mesh_cache import load_parts, parts_key, save_parts
from simplehands.geometry.mesh_repair import repair_surface, union_mass
from simplehands.geometry.shapes import Shape
from simplehands.geometry.symmetry import SymmetryGroup

FloatArray = NDArray[np.float64]

#: A mesh whose convex hull is within this fraction of its own volume counts as convex
#: (a triangulated convex solid matches its hull to rounding; real concavities of
#: interest remove far more than 0.1 %).
CONVEX_RTOL = 1e-3

#: CoACD's concavity threshold: larger is coarser and faster. 0.05 (its default) keeps
#: a 1 cm wall or a notch as its own piece while finishing in a second or two.
COACD_THRESHOLD = 0.05

#: Upper bound on convex pieces; MuJoCo handles dozens easily, and more would slow
#: every collision check of a bin scene.
COACD_MAX_PARTS = 32

#: CoACD's search settings besides the threshold (docs/guide/performance.md measures
#: quality against time): a shallower, smaller tree search than CoACD's defaults,
#: which took minutes on a 2,500-triangle part. The voxel remesh that closes a broken
#: surface first is CoACD's default, 50 cells across (measured on the mug as a broken
#: file, benchmarks/bench_mug_decomposition.py --sweep: its hulls' volume +44 % over
#: the solid in 38 s of CPU, against +61 % in 23 s at 30 cells, whose 3 mm cells are
#: as thick as the 3.5 mm wall; 80 cells gave +30 % in 81 s). Chosen as the most
#: accurate within twice the old time; a closed surface is not remeshed.
COACD_SEARCH = {
    "preprocess_resolution": 50,
    "resolution": 1000,
    "mcts_nodes": 10,
    "mcts_iterations": 60,
    "mcts_max_depth": 2,
}

#: Largest mesh accepted (triangles): decomposition time grows with the size, and a
#: grasp only needs the part's shape to a millimetre or so.
MAX_FACES = 100_000

#: Volumes below this (m^3, a 1 mm cube) mean "no solid here".
MIN_VOLUME = 1e-9


def _readonly(a: FloatArray) -> FloatArray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True, slots=True, eq=False)
class MeshObject:
    """A uniform-density solid bounded by a closed triangle mesh, in metres.

    Build it with :meth:`load` (a file) or :meth:`from_arrays`. The object frame is
    the mesh's own axes moved to its centre of mass.

    Parameters
    ----------
    path : str
        The source file as given ("" for an in-memory mesh).
    vertices : (n, 3) float, m
        Vertices, centred at the centre of mass. Read-only.
    faces : (f, 3) int
        Triangles, counter-clockwise seen from outside. Read-only.
    parts : tuple of (k, 3) float arrays, m
        Vertices of the convex pieces (one piece, the hull, for a convex mesh).
    density : float, kg/m^3
    scale : float
        The factor applied to the file's coordinates (e.g. 0.001 for a file in mm).
    """

    path: str
    vertices: FloatArray
    faces: NDArray[np.int64]
    parts: tuple[FloatArray, ...]
    density: float = PLASTIC_DENSITY
    scale: float = 1.0
    threshold: float = COACD_THRESHOLD
    seed: int = 0
    _volume: float = field(default=0.0, repr=False)
    _inertia: FloatArray = field(default_factory=lambda: np.zeros((3, 3)), repr=False)

    # --- construction -------------------------------------------------------------------
    @classmethod
    def load(
        cls,
        path: str | os.PathLike[str],
        *,
        scale: float = 1.0,
        density: float = PLASTIC_DENSITY,
        threshold: float = COACD_THRESHOLD,
        seed: int = 0,
    ) -> MeshObject:
        """Read a mesh file with trimesh, validate it and decompose it if non-convex.

        Raises
        ------
        ParameterError
            ``mesh`` if the file is missing, unreadable, not closed or has no volume;
            ``scale``/``density`` if not positive.
        """
        import trimesh

        spath = os.fspath(path)
        check_positive("scale", scale)
        check_positive("density", density)
        if not os.path.isfile(spath):
            raise ParameterError("mesh", spath, "an existing STL/OBJ/PLY file")
        try:
            mesh = trimesh.load(spath, force="mesh")
        except Exception as exc:  # trimesh raises many types for bad files
            raise ParameterError("mesh", spath, f"a readable STL/OBJ/PLY mesh ({exc})") from None
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            raise ParameterError("mesh", spath, "a file holding a triangle mesh")
        return cls.from_arrays(
            mesh.vertices * scale,
            mesh.faces,
            density=density,
            path=spath,
            scale=scale,
            threshold=threshold,
            seed=seed,
        )

    @classmethod
    def from_arrays(
        cls,
        vertices: ArrayLike,
        faces: ArrayLike,
        *,
        density: float = PLASTIC_DENSITY,
        path: str = "",
        scale: float = 1.0,
        threshold: float = COACD_THRESHOLD,
        seed: int = 0,
    ) -> MeshObject:
        """An object from vertices ``(n, 3)`` (m, any origin) and triangles ``(f, 3)``."""
        import trimesh

        label = path or "<mesh>"
        check_positive("density", density)
        check_positive("threshold", threshold)
        v = np.asarray(vertices, dtype=np.float64)
        f = np.asarray(faces)
        if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
            raise ParameterError("mesh", label, "vertices (n, 3) and triangles (f, 3)")
        if not np.all(np.isfinite(v)):
            raise ParameterError("mesh", label, "finite vertex coordinates")
        if len(f) > MAX_FACES:
            raise ParameterError(
                "mesh", label, f"at most {MAX_FACES} triangles, got {len(f)} (simplify it first)"
            )
        # process=True merges duplicate vertices (an STL repeats every corner).
        mesh = trimesh.Trimesh(vertices=v, faces=f, process=True)
        # A flat or stick-like surface bounds no solid, closed or not: refused before
        # any repair is tried.
        if not _hull_volume(np.asarray(mesh.vertices, dtype=np.float64)) > MIN_VOLUME:
            raise ParameterError("mesh", label, f"a solid with volume > {MIN_VOLUME:g} m^3")
        closed = mesh.is_watertight or repair_surface(mesh, label)
        if closed:
            # Inward-facing triangles give a negative volume: make the winding
            # consistent and outward, which the mass properties and CoACD assume.
            mesh.fix_normals()
            if mesh.volume < 0:
                mesh.invert()
            if not mesh.volume > MIN_VOLUME:
                raise ParameterError("mesh", label, f"a solid with volume > {MIN_VOLUME:g} m^3")
            mesh.apply_translation(-mesh.center_mass)
            mesh.density = density
            volume, inertia = float(mesh.volume), np.array(mesh.moment_inertia, dtype=np.float64)
            parts = _convex_parts(mesh, threshold=threshold, seed=seed, label=label)
        else:
            parts = _convex_parts(mesh, threshold=threshold, seed=seed, label=label, force=True)
            volume, com, inertia = union_mass(parts, density)
            if not volume > MIN_VOLUME:
                raise ParameterError("mesh", label, f"a solid with volume > {MIN_VOLUME:g} m^3")
            mesh.apply_translation(-com)
            parts = tuple(_readonly(p - com) for p in parts)
        return cls(
            path=path,
            vertices=_readonly(np.array(mesh.vertices, dtype=np.float64)),
            faces=np.array(mesh.faces, dtype=np.int64),
            parts=parts,
            density=float(density),
            scale=float(scale),
            threshold=float(threshold),
            seed=int(seed),
            _volume=volume,
            _inertia=_readonly(inertia),
        )

    def __post_init__(self) -> None:
        self.faces.setflags(write=False)
        for p in self.parts:
            p.setflags(write=False)

    # --- ObjectSpec ---------------------------------------------------------------------
    @property
    def name(self) -> str:
        return f"mesh:{self.path}" if self.path else "mesh"

    def shapes(self) -> tuple[Shape, ...]:
        return tuple(Shape("mesh", (), vertices=p) for p in self.parts)

    @property
    def volume(self) -> float:
        """Volume, m^3."""
        return self._volume

    @property
    def mass(self) -> float:
        """Mass, kg."""
        return self.density * self._volume

    @property
    def com(self) -> FloatArray:
        """(3,) float, m: the centre of mass (the object origin by construction)."""
        return _readonly(np.zeros(3))

    @property
    def inertia(self) -> FloatArray:
        """(3, 3) float, kg m^2, about the com, object axes."""
        return self._inertia

    @property
    def bounding_radius(self) -> float:
        return float(np.max(np.linalg.norm(self.vertices, axis=1)))

    @property
    def symmetry(self) -> SymmetryGroup:
        """The identity (mesh symmetry is not detected; see the module docstring)."""
        return SymmetryGroup.trivial()

    @property
    def is_convex(self) -> bool:
        """True if the mesh was kept as a single convex piece."""
        return len(self.parts) == 1

    def to_trimesh(self) -> Any:
        """The (centred, scaled) surface as a ``trimesh.Trimesh``."""
        import trimesh

        m = trimesh.Trimesh(vertices=self.vertices, faces=self.faces, process=False)
        m.density = self.density
        return m

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict; a file mesh stores its path (re-read by ``from_dict``)."""
        d: dict[str, Any] = {
            "kind": "mesh",
            "path": self.path,
            "scale": self.scale,
            "density": self.density,
            "threshold": self.threshold,
            "seed": self.seed,
        }
        if not self.path:
            # The mesh is in memory only, so its surface is the data (in metres).
            d["vertices"] = self.vertices.tolist()
            d["faces"] = self.faces.tolist()
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> MeshObject:
        """Inverse of :meth:`to_dict`."""
        kw = {k: d[k] for k in ("density", "threshold", "seed") if k in d}
        if d.get("path"):
            return cls.load(d["path"], scale=float(d.get("scale", 1.0)), **kw)
        if "vertices" not in d or "faces" not in d:
            raise ParameterError("mesh", d, "a dict with 'path', or 'vertices' and 'faces'")
        return cls.from_arrays(d["vertices"], d["faces"], **kw)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MeshObject):
            return NotImplemented
        return (
            self.path == other.path
            and self.density == other.density
            and self.scale == other.scale
            and self.vertices.shape == other.vertices.shape
            and bool(np.allclose(self.vertices, other.vertices, rtol=0, atol=1e-12))
        )

    def __hash__(self) -> int:
        return hash((self.path, self.density, self.scale, self.vertices.shape))


def _convex_parts(
    mesh: Any, *, threshold: float, seed: int, label: str, force: bool = False
) -> tuple[FloatArray, ...]:
    """Vertices of convex pieces covering ``mesh``: its hull if convex, else CoACD's
    (from the on-disk cache when this mesh was decomposed with these settings)."""
    if not force:
        hull = mesh.convex_hull
        if hull.volume <= mesh.volume * (1.0 + CONVEX_RTOL):
            return (_readonly(np.array(hull.vertices, dtype=np.float64)),)
    import coacd

    settings = {"threshold": float(threshold), "max_convex_hull": COACD_MAX_PARTS}
    settings |= {"seed": int(seed), **COACD_SEARCH}
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces, dtype=np.int64)
    key = parts_key(vertices, faces, settings)
    cached = load_parts(key, COACD_MAX_PARTS)
    if cached is not None:
        return tuple(_readonly(p) for p in cached)
    # CoACD logs every step at "info"; only real problems should reach the user.
    coacd.set_log_level("error")
    print(
        f"decomposing mesh={label!r} ({len(faces)} triangles) into convex parts "
        "(once: the parts are cached) ...",
        file=sys.stderr,
        flush=True,
    )
    t0 = time.perf_counter()
    result = coacd.run_coacd(coacd.Mesh(vertices, faces), **settings)
    parts = []
    for verts, _faces in result:
        v = np.array(verts, dtype=np.float64)
        if v.shape[0] >= 4 and _hull_volume(v) > MIN_VOLUME * 1e-3:
            parts.append(_readonly(v))
    if not parts:
        raise ParameterError("mesh", label, "a shape CoACD splits into convex pieces")
    print(
        f"  {len(parts)} convex parts in {time.perf_counter() - t0:.1f} s",
        file=sys.stderr,
        flush=True,
    )
    save_parts(key, tuple(parts))
    return tuple(parts)


def _hull_volume(v: FloatArray) -> float:
    from scipy.spatial import ConvexHull, QhullError

    try:
        return float(ConvexHull(v).volume)
    except QhullError:  # flat or degenerate piece
        return 0.0


def mesh_volume_of_parts(parts: tuple[FloatArray, ...]) -> float:
    """Sum of the convex pieces' volumes, m^3 (overlaps counted twice)."""
    return math.fsum(_hull_volume(p) for p in parts)
