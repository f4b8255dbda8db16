"""Stepping a :class:`~simplehands.sim.physics.Physics` in chunks, watching for trouble.

The controller acts once per chunk (``chunk_steps`` MuJoCo steps, 20 ms by default):
every command is a servo target *speed* that MuJoCo integrates inside the step, so no
Python runs per step and the episode loop costs little more than the engine itself
(``benchmarks/bench_episode.py``). After each chunk the runner checks for divergence
and hands the state to an optional recorder (video frames).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from simplehands.sim.physics import Physics

#: Chunks in a row with interpenetration past the tolerance that count as divergence.
PERSIST_CHUNKS = 2


class Diverged(Exception):
    """Raised inside an episode when the simulation diverged; becomes a status."""


@dataclass(slots=True)
class Runner:
    """Chunked stepping with divergence checks.

    Parameters
    ----------
    physics : Physics
    chunk_steps : int
        MuJoCo steps per controller chunk.
    penetration_tol : float, m
        Interpenetration deeper than this in ``PERSIST_CHUNKS`` chunks in a row counts
        as divergence.
    recorder : callable, optional
        Called as ``recorder(physics)`` after every chunk.
    trace : list, optional
        If given, the full state before every chunk is appended to it, so that a
        benchmark can replay the exact trajectory with bare ``mj_step`` calls.
    """

    physics: Physics
    chunk_steps: int = 20
    penetration_tol: float = 0.01
    recorder: Callable[[Physics], None] | None = None
    trace: list[object] | None = None
    steps: int = field(default=0, init=False)
    _deep: int = field(default=0, init=False)

    @property
    def chunk_time(self) -> float:
        return self.chunk_steps * self.physics.timestep

    def reset_checks(self) -> None:
        """Forget the interpenetration count (a restored state starts afresh)."""
        self._deep = 0

    def chunk(self) -> None:
        """Step one chunk; raise :class:`Diverged` if the state went bad."""
        ph = self.physics
        if self.trace is not None:
            self.trace.append(ph.get_state())
        ph.step(self.chunk_steps)
        self.steps += self.chunk_steps
        if ph.warned():  # one C call decides almost every chunk
            why = ph.divergence()
            if why:
                raise Diverged(why)
        # Interpenetration must persist over two chunks: a convex-convex contact
        # (cylinder on cylinder) can report one deep sample that the next step resolves.
        if ph.penetrates(self.penetration_tol):
            self._deep += 1
            if self._deep >= PERSIST_CHUNKS:
                depth = ph.penetration()
                raise Diverged(f"interpenetration {depth:.4f} m > {self.penetration_tol:g} m")
        else:
            self._deep = 0
        if self.recorder is not None:
            self.recorder(ph)

    def run_for(self, duration: float) -> None:
        """Step for ``duration`` seconds (rounded up to whole chunks)."""
        ph = self.physics
        end = ph.time + duration - 1e-9
        while ph.time < end:
            self.chunk()

    def run_until(self, done: Callable[[], bool], limit: float) -> bool:
        """Step until ``done()`` (checked after each chunk) or ``limit`` seconds pass.

        Returns
        -------
        bool
            Whether ``done()`` became true.
        """
        ph = self.physics
        end = ph.time + limit - 1e-9
        while ph.time < end:
            self.chunk()
            if done():
                return True
        return False
