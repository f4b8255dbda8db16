"""All stable poses of a prism on the palm: multi-start descent, deduplication, orbits.

Fig. 9 of the paper shows three isolated wells of U(x, y, psi) for the 3-4-5 prism
face up and says there will be at least three more flipped. This module finds every
local minimum it can reach: damped Newton descent (exact gradient and Hessian of
:mod:`simplehands.stability.prism`) from many random starts with all fingers on the
prism, for the prism face up and turned over; converged points are deduplicated,
checked (zero gradient and positive-definite Hessian where U is smooth; where a finger
meets a vertex, a sampled neighbourhood must not go lower) and grouped into orbits of
the hand's rotational symmetry (rotating the whole configuration by 2 pi / N).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import check_int_range
from simplehands.geometry.section import ray_entry
from simplehands.stability.prism import (
    PrismGrasp,
    evaluate,
    mirror_configuration,
    potential,
    rotate_configuration,
    wrap_angle,
)

#: Descent stops when |grad U| falls below this (k rad^2 per length or rad); the
#: round-off floor of the gradient of U ~ 0.1 is ~1e-10, Newton gets there in a step.
GRAD_TOL = 1e-8
#: Two minima closer than this in (x, y, psi) are the same one.
SAME_POSE_TOL = 1e-5
#: A minimum needs every Hessian eigenvalue above this (k rad^2 per unit^2).
EIG_TOL = 1e-9
#: Neighbourhood sampling for the local-minimum check: radius and sample count.
PROBE_RADIUS = 1e-4
PROBE_SAMPLES = 64
#: Largest Newton step (length or rad): keeps a step from leaping across wells.
MAX_STEP = 0.25


@dataclass(frozen=True, slots=True)
class PrismMinimum:
    """One stable pose of the prism.

    Attributes
    ----------
    q : (3,) float
        ``(x, y, psi)``: centroid relative to the palm centre (length) and rotation (rad).
    face : str
        ``"up"`` or ``"down"`` (prism turned over).
    energy : float
        U at the minimum (k rad^2).
    hessian_eigenvalues : (3,) float
        Ascending eigenvalues of the stiffness matrix.
    theta : (N,) float, rad
        Finger angles (what the encoders read).
    edges : (N,) int
        Entry edge of each finger's ray (index into the polygon's vertices).
    smooth : bool
        U is smooth here (no finger on a vertex); else the minimum was verified by
        sampling its neighbourhood.
    orbit : int
        Id of its symmetry orbit (minima related by rotating by 2 pi / N).
    """

    q: NDArray[np.float64]
    face: str
    energy: float
    hessian_eigenvalues: NDArray[np.float64]
    theta: NDArray[np.float64]
    edges: NDArray[np.int64]
    smooth: bool
    orbit: int = -1

    def to_dict(self) -> dict[str, Any]:
        """JSON-able record (the CLI's ``minima`` entries)."""
        return {
            "x": float(self.q[0]),
            "y": float(self.q[1]),
            "psi": float(self.q[2]),
            "face": self.face,
            "energy": self.energy,
            "hessian_eigenvalues": self.hessian_eigenvalues.tolist(),
            "theta": self.theta.tolist(),
            "edges": self.edges.tolist(),
            "smooth": self.smooth,
            "orbit": self.orbit,
        }


@dataclass(frozen=True, slots=True)
class MinimaSearch:
    """Result of :func:`find_minima`.

    Attributes
    ----------
    minima : tuple of PrismMinimum
        Sorted by face, orbit, then psi.
    orbits : tuple of tuple of int
        Indices into ``minima`` of each symmetry orbit.
    starts : dict
        Per face: starts used, how many converged to a listed minimum, how many ended
        with a finger off the prism (the prism escaped between the fingers: the flat
        U = 0 or lower-contact region, not a grasp), how many did not converge.
    """

    minima: tuple[PrismMinimum, ...]
    orbits: tuple[tuple[int, ...], ...]
    starts: dict[str, dict[str, int]] = field(default_factory=dict)


def sample_starts(grasp: PrismGrasp, n: int, *, rng: np.random.Generator) -> NDArray[np.float64]:
    """``n`` random configurations (n, 3) with every finger on the prism.

    Centroids uniform in the palm disk, rotations uniform; rejection keeps those
    that are feasible and touched by all fingers.
    """
    r_palm = grasp.layout.palm_radius
    kept: list[NDArray[np.float64]] = []
    total = 0
    for _ in range(200):
        m = 4 * n
        r = r_palm * np.sqrt(rng.uniform(size=m))
        phi = rng.uniform(-math.pi, math.pi, size=m)
        psi = rng.uniform(-math.pi, math.pi, size=m)
        q = np.stack([r * np.cos(phi), r * np.sin(phi), psi], axis=-1)
        st = evaluate(grasp, q)
        ok = st.feasible & np.all(st.contact, axis=-1)
        kept.append(q[ok])
        total += int(ok.sum())
        if total >= n:
            break
    return np.concatenate(kept)[:n]


def descend(
    grasp: PrismGrasp, q0: NDArray[np.float64], *, max_iter: int = 200
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Damped Newton descent from each row of ``q0`` (M, 3), all at once.

    The Newton step uses |eigenvalues| of the Hessian (a descent direction even at a
    saddle) and is backtracked until U decreases (Armijo).

    Returns
    -------
    q : (M, 3) float
        Final configurations.
    converged : (M,) bool
        |grad U| < GRAD_TOL.
    """
    q = np.array(q0, dtype=np.float64)
    converged = np.zeros(q.shape[0], dtype=bool)
    # A point whose backtracking finds no decrease (a crease or round-off floor)
    # is frozen: more iterations cannot move it.
    stalled = np.zeros(q.shape[0], dtype=bool)
    for _ in range(max_iter):
        st = evaluate(grasp, q)
        gnorm = np.linalg.norm(st.grad, axis=-1)
        converged = st.feasible & (gnorm < GRAD_TOL)
        todo = np.flatnonzero(~converged & ~stalled & np.isfinite(gnorm))
        if todo.size == 0:
            break
        g, hmat, u0 = st.grad[todo], st.hess[todo], st.energy[todo]
        w, v = np.linalg.eigh(hmat)
        w = np.maximum(np.abs(w), 1e-8)
        step = -np.einsum("mij,mj->mi", v, np.einsum("mji,mj->mi", v, g) / w)
        norm = np.linalg.norm(step, axis=-1, keepdims=True)
        step *= np.minimum(1.0, MAX_STEP / np.maximum(norm, 1e-300))
        slope = np.sum(g * step, axis=-1)
        alpha = np.zeros(todo.size)
        trying = np.arange(todo.size)
        a = 1.0
        for _ in range(30):
            trial = q[todo[trying]] + a * step[trying]
            ok = potential(grasp, trial) <= u0[trying] + 1e-4 * a * slope[trying]
            alpha[trying[ok]] = a
            trying = trying[~ok]
            if trying.size == 0:
                break
            a *= 0.5
        stalled[todo[alpha == 0.0]] = True
        new = q[todo] + alpha[:, None] * step
        new[:, 2] = wrap_angle(new[:, 2])
        q[todo] = new
    return q, converged


def _is_local_min(grasp: PrismGrasp, q: NDArray[np.float64], *, rng: np.random.Generator) -> bool:
    """No sampled point within PROBE_RADIUS of ``q`` has lower U (the kink check)."""
    d = rng.normal(size=(PROBE_SAMPLES, 3))
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    d *= PROBE_RADIUS * rng.uniform(0.05, 1.0, size=(PROBE_SAMPLES, 1))
    u0 = float(potential(grasp, q))
    return bool(np.all(potential(grasp, q + d) >= u0 - 1e-14))


def _same(a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    diff = a - b
    diff[2] = float(wrap_angle(diff[2]))
    return bool(np.linalg.norm(diff) < SAME_POSE_TOL)


def find_minima(
    grasp: PrismGrasp,
    *,
    rng: np.random.Generator,
    starts: int = 200,
    flipped: bool = True,
) -> MinimaSearch:
    """Every stable pose reached from ``starts`` random starts per face.

    Parameters
    ----------
    grasp : PrismGrasp
        The prism face up (``grasp.flipped()`` is searched too if ``flipped``).
    rng : numpy.random.Generator
        Source of the random starts and neighbourhood probes.
    starts : int
        Random starts per face.
    flipped : bool
        Also search the prism turned over.

    Returns
    -------
    MinimaSearch
    """
    starts = check_int_range("starts", starts, 1)
    faces = [grasp, grasp.flipped()] if flipped else [grasp]
    found: list[PrismMinimum] = []
    counts: dict[str, dict[str, int]] = {}
    for g in faces:
        q0 = sample_starts(g, starts, rng=rng)
        q, conv = descend(g, q0)
        st = evaluate(g, q)
        all_contact = np.all(st.contact, axis=-1)
        c = {"starts": int(q0.shape[0]), "minimum": 0, "escaped": 0, "unconverged": 0, "saddle": 0}
        for i in range(q.shape[0]):
            if not all_contact[i]:
                c["escaped"] += 1
                continue
            eig = np.linalg.eigvalsh(st.hess[i])
            if st.smooth[i]:
                if not conv[i]:
                    c["unconverged"] += 1
                    continue
                if eig[0] <= EIG_TOL:
                    c["saddle"] += 1
                    continue
            elif not _is_local_min(g, q[i], rng=rng):
                c["unconverged"] += 1
                continue
            c["minimum"] += 1
            if any(m.face == g.face and _same(m.q, q[i]) for m in found):
                continue
            found.append(
                PrismMinimum(
                    q=q[i].copy(),
                    face=g.face,
                    energy=float(st.energy[i]),
                    hessian_eigenvalues=eig,
                    theta=st.theta[i].copy(),
                    edges=_entry_edges(g, q[i]),
                    smooth=bool(st.smooth[i]),
                )
            )
        counts[g.face] = c
    return _with_orbits(found, grasp.layout.n_fingers, counts)


def _entry_edges(grasp: PrismGrasp, q: NDArray[np.float64]) -> NDArray[np.int64]:
    return ray_entry(grasp.polygon, q, grasp.ray_origins, grasp.ray_directions).edge


def symmetry_orbits(
    minima: list[PrismMinimum] | tuple[PrismMinimum, ...], n_fingers: int
) -> list[list[int]]:
    """Group minima (same face) mapped onto each other by rotations of 2 pi k / N."""
    orbit_of = [-1] * len(minima)
    orbits: list[list[int]] = []
    for i, m in enumerate(minima):
        if orbit_of[i] >= 0:
            continue
        orbit_of[i] = len(orbits)
        members = [i]
        for k in range(1, n_fingers):
            img = rotate_configuration(m.q, 2.0 * math.pi * k / n_fingers)
            for j, other in enumerate(minima):
                if orbit_of[j] < 0 and other.face == m.face and _same(other.q, img):
                    orbit_of[j] = orbit_of[i]
                    members.append(j)
        orbits.append(members)
    return orbits


def _with_orbits(
    found: list[PrismMinimum], n_fingers: int, counts: dict[str, dict[str, int]]
) -> MinimaSearch:
    orbits = symmetry_orbits(found, n_fingers)
    labelled: list[PrismMinimum] = []
    for oid, members in enumerate(orbits):
        for j in members:
            m = found[j]
            labelled.append(
                PrismMinimum(
                    m.q, m.face, m.energy, m.hessian_eigenvalues, m.theta, m.edges, m.smooth, oid
                )
            )
    labelled.sort(key=lambda m: (m.face != "up", m.orbit, float(m.q[2])))
    final_orbits = tuple(
        tuple(i for i, m in enumerate(labelled) if m.orbit == oid) for oid in range(len(orbits))
    )
    return MinimaSearch(minima=tuple(labelled), orbits=final_orbits, starts=counts)


def mirror_pairs(minima: tuple[PrismMinimum, ...] | list[PrismMinimum]) -> list[tuple[int, int]]:
    """Pairs (i, j): face-up minimum i mirrored across the palm's x axis is flipped j.

    The default hand is symmetric about the x axis (pivots at 0, +-2 pi / 3), so the
    mirror image of a face-up pose, ``(x, -y, -psi)``, is a pose of the flipped prism
    with the same energy: the flipped minima are the face-up ones mirrored.
    """
    pairs = []
    for i, m in enumerate(minima):
        if m.face != "up":
            continue
        img = mirror_configuration(m.q)
        for j, other in enumerate(minima):
            if other.face == "down" and _same(other.q, img):
                pairs.append((i, j))
    return pairs
