"""The Shape primitive's validation and round trip."""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry import Shape


def test_round_trip_and_normalisation() -> None:
    s = Shape("box", (0.01, 0.02, 0.03), pos=(0.0, 0.0, 0.1), quat=(1.0, 0.0, 0.0, 1e-9))
    assert abs(np.linalg.norm(s.quat) - 1.0) < 1e-15
    assert Shape.from_dict(s.to_dict()) == s
    m = Shape("mesh", (), vertices=np.eye(4, 3))
    assert Shape.from_dict(m.to_dict()) == m
    assert m.vertices is not None and not m.vertices.flags.writeable
    assert hash(m) == hash(Shape.from_dict(m.to_dict()))


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [
        ({"kind": "torus", "size": (1.0,)}, "kind"),
        ({"kind": "sphere", "size": (1.0, 2.0)}, "size"),
        ({"kind": "sphere", "size": (-1.0,)}, "size"),
        ({"kind": "sphere", "size": (1.0,), "quat": (2.0, 0.0, 0.0, 0.0)}, "quat"),
        ({"kind": "sphere", "size": (1.0,), "pos": (0.0, 0.0)}, "pos"),
        ({"kind": "mesh", "size": ()}, "vertices"),
        ({"kind": "mesh", "size": (), "vertices": np.zeros((3, 3))}, "vertices"),
        ({"kind": "sphere", "size": (1.0,), "vertices": np.zeros((4, 3))}, "vertices"),
    ],
)
def test_invalid(kwargs: dict[str, object], param: str) -> None:
    with pytest.raises(ParameterError) as info:
        Shape(**kwargs)  # type: ignore[arg-type]
    assert info.value.name == param
