"""Will this grasp hold one part? A prediction from the encoders before the lift.

A blind bin grasp that will come up empty often shows it as soon as the close
settles, before the withdraw: the fingers stall high on the pile with a part pinched
at their tips, which the lift then drops (docs/derivations/capture.md). A
:class:`CapturePredictor` learns the probability that a grasp ends with exactly one
part held from the encoder readings taken when its close settled, on the rows of a
bin grasp table (column ``closed_encoders``, labelled by the truth ``n_held``), so
that a strategy can give a grasp up and make it again elsewhere instead of lifting.

The readings are sorted before they are compared: the fingers are identical and the
blind grasp's yaw is arbitrary with respect to the parts, so which finger read what
says little about capture, and sorting makes the features invariant to the hand's
rotations and reflections (5 fingers: 10 orderings per reading).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyarrow as pa
from numpy.typing import NDArray
from sklearn.neighbors import KNeighborsClassifier

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.localize.features import check_columns
from simplehands.tables.enums import Status

#: Neighbours that vote (a 4800-grasp table holds about 1000 failed closes; 15 gives a
#: probability in steps of 1/15, fine enough for a threshold near 0.5).
DEFAULT_NEIGHBORS = 15


def capture_features(encoders: NDArray[np.float64]) -> NDArray[np.float64]:
    """(n, N) or (N,) readings, rad -> the same, each row sorted (finger order dropped)."""
    return np.sort(np.asarray(encoders, dtype=np.float64), axis=-1)


@dataclass(frozen=True)
class CapturePredictor:
    """P(exactly one part held after the withdraw | encoders when the close settled).

    Build with :meth:`fit` or :meth:`from_table`.

    Attributes
    ----------
    model : sklearn.neighbors.KNeighborsClassifier or None
        Fitted on sorted readings; class 1 is "one part held". None if every
        training grasp ended the same way (the prediction is then ``base_rate``).
    n_samples : int
        Grasps it was fitted on.
    base_rate : float
        Their fraction holding one part.
    """

    model: KNeighborsClassifier | None
    n_samples: int
    base_rate: float

    @classmethod
    def fit(
        cls,
        closed_encoders: NDArray[np.float64],
        one_held: NDArray[np.bool_],
        *,
        n_neighbors: int = DEFAULT_NEIGHBORS,
    ) -> CapturePredictor:
        """Fit on (n, N) readings (rad) and whether each grasp held exactly one part.

        With fewer grasps than ``n_neighbors`` all of them vote; if they all ended the
        same way, the prediction is that outcome everywhere (``model`` is None).

        Raises
        ------
        SimpleHandsError
            No grasps, or readings and outcomes of different lengths.
        ParameterError
            ``n_neighbors`` < 1.
        """
        x = capture_features(np.asarray(closed_encoders, dtype=np.float64))
        y = np.asarray(one_held, dtype=bool)
        if x.ndim != 2 or x.shape[0] != y.shape[0]:
            raise SimpleHandsError("capture predictor: readings and outcomes do not match")
        if isinstance(n_neighbors, bool) or not isinstance(n_neighbors, int) or n_neighbors < 1:
            raise ParameterError("n_neighbors", n_neighbors, "an integer >= 1")
        if x.shape[0] == 0:
            raise SimpleHandsError("capture predictor: no grasps to learn from")
        base = float(y.mean())
        if y.all() or not y.any():
            return cls(model=None, n_samples=int(x.shape[0]), base_rate=base)
        k = min(n_neighbors, x.shape[0])
        model = KNeighborsClassifier(n_neighbors=k).fit(x, y.astype(int))
        return cls(model=model, n_samples=int(x.shape[0]), base_rate=base)

    @classmethod
    def from_table(
        cls,
        table: pa.Table,
        *,
        preparation: str | None = None,
        n_neighbors: int = DEFAULT_NEIGHBORS,
    ) -> CapturePredictor:
        """Fit on a bin grasp table's rows that did not diverge and recorded the close.

        ``preparation`` keeps only the grasps made after that preparation (column
        ``preparation``, e.g. ``"shake+sweep"``): how the bin was prepared changes
        what a reading says about capture (a part alone on the floor and a part
        pulled from a heap can stop the fingers alike).
        """
        check_columns(table, ("closed_encoders", "n_held", "status", "preparation"))
        status = table.column("status").to_pylist()
        prep = table.column("preparation").to_pylist()
        rows = table.column("closed_encoders").to_pylist()
        n_held = np.asarray(table.column("n_held").to_pylist(), dtype=float)
        keep = [
            i
            for i, r in enumerate(rows)
            if status[i] != Status.DIVERGED
            and (preparation is None or prep[i] == preparation)
            and r
            and np.all(np.isfinite(r))
        ]
        if not keep:
            raise SimpleHandsError(
                "capture predictor: the table has no closed_encoders"
                + (f" after preparation {preparation!r}" if preparation else "")
                + " (bin tables built by simplehands.tasks.binpick.tables record them)"
            )
        x = np.asarray([rows[i] for i in keep], dtype=np.float64)
        return cls.fit(x, n_held[keep] == 1, n_neighbors=n_neighbors)

    def p_one(self, closed_encoders: NDArray[np.float64]) -> NDArray[np.float64]:
        """P(one part held) for (N,) or (n, N) readings (rad); NaN readings give 0."""
        x = np.atleast_2d(capture_features(closed_encoders))
        out = np.zeros(x.shape[0])
        ok = np.all(np.isfinite(x), axis=1)
        if ok.any():
            if self.model is None:
                out[ok] = self.base_rate
            else:
                out[ok] = self.model.predict_proba(x[ok])[:, 1]
        return out
