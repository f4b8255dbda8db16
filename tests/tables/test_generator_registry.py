"""A table config names its generator; only built-ins and registered entry points resolve.

``simplehands_test_generators-0.0.0.dist-info`` beside this file is a test-only
installed distribution (this folder is on ``sys.path`` in the tests and their Dask
workers) that registers ``random_generator:sample`` under the entry-point group
``simplehands.generators`` as ``random``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from simplehands.errors import ParameterError
from simplehands.tables.build import build_table
from simplehands.tables.chunk import GENERATOR_FUNCTIONS, resolve_generator
from simplehands.tables.spec import TableSpec


def test_every_built_in_resolves() -> None:
    for name in GENERATOR_FUNCTIONS:
        assert callable(resolve_generator(name))


def test_a_registered_generator_resolves_by_name_and_by_value() -> None:
    import random_generator  # type: ignore[import-not-found]

    assert resolve_generator("random") is random_generator.sample
    assert resolve_generator("random_generator:sample") is random_generator.sample


@pytest.mark.parametrize(
    "name",
    [
        "os:system",  # importable, callable, never registered
        "simplehands.tasks.binpick.tables:table_spec",
        "random_generator:_unregistered",
        "nosuchgenerator",
    ],
)
def test_an_unregistered_generator_is_refused_before_any_import(name: str) -> None:
    with pytest.raises(ParameterError, match=r"generator=.*simplehands\.generators"):
        resolve_generator(name)
    # A config naming it is refused when it is read, before anything is built.
    with pytest.raises(ParameterError, match=r"generator=.*simplehands\.generators"):
        TableSpec.from_dict({"generator": name, "samples": 2})


def test_a_table_builds_from_a_registered_generator(tmp_path: Path) -> None:
    report = build_table(
        TableSpec(generator="random", samples=4, chunk_size=2),
        tmp_path / "t",
        workers=0,
        progress=False,
    )
    assert report.samples == 4 and report.chunks_built == 2
