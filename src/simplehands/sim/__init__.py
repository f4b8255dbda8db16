"""MuJoCo simulation of the simple hand: scenes, grasp episodes, settling, shake/sweep.

The stateful, thin layer (ARCHITECTURE.md): specs in, frozen outcomes out; MuJoCo's
``MjData`` stays inside :class:`~simplehands.sim.physics.Physics`.
"""

from simplehands._mujoco_log import route_mujoco_log
from simplehands.sim.episode import (
    EpisodeSpec,
    bin_episode,
    close,
    held_objects,
    physics_for,
    reach,
    release,
    reopen,
    run_grasp,
    withdraw,
)
from simplehands.sim.outcome import GraspOutcome
from simplehands.sim.physics import Physics
from simplehands.sim.scene import BIN_FRICTION, SceneSpec, scene_mjcf
from simplehands.sim.settle import SettleCriteria, SettleDetector

route_mujoco_log()  # MuJoCo's warnings: never MUJOCO_LOG.TXT in the user's folder

__all__ = [
    "BIN_FRICTION",
    "EpisodeSpec",
    "GraspOutcome",
    "Physics",
    "SceneSpec",
    "SettleCriteria",
    "SettleDetector",
    "bin_episode",
    "close",
    "held_objects",
    "physics_for",
    "reach",
    "release",
    "reopen",
    "run_grasp",
    "scene_mjcf",
    "withdraw",
]
