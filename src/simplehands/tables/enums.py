"""The closed sets of names a grasp table uses, as ``StrEnum`` s.

Each member *is* its string (``Scene.BIN == "bin"``), so specs, tables and JSON hold
the same strings as before these enums existed; :meth:`TableSpec.to_dict
<simplehands.tables.spec.TableSpec.to_dict>` writes plain ``str`` values, so spec
digests are unchanged.
"""

from __future__ import annotations

from enum import StrEnum


class Status(StrEnum):
    """How a grasp's simulation ended (the ``status`` column)."""

    OK = "ok"
    DIVERGED = "diverged"
    TIMEOUT = "timeout"


class Scene(StrEnum):
    """Where the objects start: on a table, on the palm, or in a bin."""

    TABLE = "table"
    PALM = "palm"
    BIN = "bin"


class Generator(StrEnum):
    """The built-in generators of grasp-table rows (custom ones are entry points)."""

    DYNAMIC = "dynamic"
    KINEMATIC = "kinematic"
    REFINE = "refine"
    BIN_ATTEMPT = "bin_attempt"
    BARRETT_DYNAMIC = "barrett-dynamic"
    BARRETT_KINEMATIC = "barrett-kinematic"
    BARRETT_REFINE = "barrett-refine"
    MEASURED = "measured"


class Sampler(StrEnum):
    """How initial object poses are drawn (:class:`~simplehands.tables.spec.SamplerSpec`)."""

    RESTING = "resting"
    UNIFORM = "uniform"
    DISK = "disk"


class Preparation(StrEnum):
    """What is done to a bin before a blind grasp (``bin_attempt`` tables, Sec. 1.1)."""

    NONE = "none"
    SHAKE = "shake"
    SWEEP = "sweep"
    SHAKE_SWEEP = "shake+sweep"
