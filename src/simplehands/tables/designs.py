"""Named hand designs for grasp tables: the Sec. 2 hand, and the bin-picking hand.

``default`` is :class:`~simplehands.hands.simple_hand.SimpleHandSpec`'s defaults;
``bin`` is the design tuned for blind capture in clutter
(:func:`~simplehands.hands.simple_hand.bin_hand`, :func:`~simplehands.sim.episode.
bin_episode`, bin friction :data:`~simplehands.sim.scene.BIN_FRICTION`).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from simplehands.errors import ParameterError

DESIGNS = ("default", "bin")


def design_settings(name: str) -> tuple[dict[str, Any], dict[str, Any], float | None]:
    """(hand dict, episode overrides, scene friction or None) of a named design."""
    if name == "default":
        return {}, {}, None
    if name == "bin":
        from simplehands.hands.simple_hand import bin_hand
        from simplehands.sim.episode import EpisodeSpec, bin_episode
        from simplehands.sim.scene import BIN_FRICTION

        base, tuned = EpisodeSpec(), bin_episode()
        episode = {
            # A nested spec (the settle criteria) as a dict: the spec is JSON.
            f.name: _plain_value(getattr(tuned, f.name))
            for f in dataclasses.fields(EpisodeSpec)
            if getattr(tuned, f.name) != getattr(base, f.name)
        }
        return bin_hand().to_dict(), episode, BIN_FRICTION
    raise ParameterError("--design", name, f"one of {', '.join(DESIGNS)}")


def _plain_value(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return dataclasses.asdict(value)
    return value
