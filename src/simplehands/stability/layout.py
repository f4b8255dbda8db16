"""Where the fingers of the analytic hand are: pivots on a circle around the palm.

The analytic models of Sec. 2 use *line* fingers pivoting on a circle of radius R
(the palm radius) around the palm centre; each finger rotates in the vertical plane
through its pivot and the palm centre, theta = 0 pointing up, increasing toward the
centre (theta = pi/2 lies on the palm).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError, check_int_range, check_positive


@dataclass(frozen=True, slots=True)
class FingerLayout:
    """Finger pivots on a circle around the palm centre.

    Parameters
    ----------
    palm_radius : float
        R, distance from the palm centre to every pivot (length unit of the model).
    angles : tuple of float
        Azimuth of each pivot about the palm normal, rad; finger 0 is usually at 0
        (on the +x axis of the hand frame).
    """

    palm_radius: float = 1.0
    angles: tuple[float, ...] = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)
    _cos: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _sin: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        check_positive("palm_radius", self.palm_radius)
        if len(self.angles) < 1:
            raise ParameterError("angles", self.angles, "at least one finger angle")
        angles = tuple(float(a) for a in self.angles)
        if not all(math.isfinite(a) for a in angles):
            raise ParameterError("angles", self.angles, "finite angles in rad")
        object.__setattr__(self, "angles", angles)
        cos = np.cos(np.asarray(angles))
        sin = np.sin(np.asarray(angles))
        cos.setflags(write=False)
        sin.setflags(write=False)
        object.__setattr__(self, "_cos", cos)
        object.__setattr__(self, "_sin", sin)

    @classmethod
    def equally_spaced(cls, n_fingers: int = 3, palm_radius: float = 1.0) -> FingerLayout:
        """``n_fingers`` pivots at equal angles, the first on the +x axis."""
        n = check_int_range("fingers", n_fingers, 1)
        return cls(palm_radius=palm_radius, angles=tuple(2.0 * math.pi * i / n for i in range(n)))

    @property
    def n_fingers(self) -> int:
        """Number of fingers N."""
        return len(self.angles)

    @property
    def pivots(self) -> NDArray[np.float64]:
        """(N, 2) float: pivot positions in the palm plane, length unit of the model."""
        return self.palm_radius * np.stack([self._cos, self._sin], axis=-1)

    def finger_coordinates(
        self, xy: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """A point in each finger's own frame.

        Parameters
        ----------
        xy : (..., 2) float
            Points in the palm plane (palm centre at the origin).

        Returns
        -------
        inward : (..., N) float
            Horizontal distance from each pivot toward the palm centre, along the
            finger's plane (the paper's ``x`` for "a finger aligned with the x-axis").
        lateral : (..., N) float
            Signed distance from each finger's plane (the paper's ``y``).
        """
        xy = np.asarray(xy, dtype=np.float64)
        px = xy[..., 0, None]
        py = xy[..., 1, None]
        inward = self.palm_radius - (px * self._cos + py * self._sin)
        lateral = -px * self._sin + py * self._cos
        return inward, lateral
