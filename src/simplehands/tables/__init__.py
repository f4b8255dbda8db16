"""Grasp tables: samples of the map from grasp inputs to outcomes (Sec. 3.1, 3.3)."""

from simplehands.tables.build import BuildReport, build_table
from simplehands.tables.enums import Generator, Preparation, Sampler, Scene, Status
from simplehands.tables.info import table_info
from simplehands.tables.spec import SamplerSpec, TableSpec
from simplehands.tables.storage import load, load_metadata

__all__ = [
    "BuildReport",
    "Generator",
    "Preparation",
    "Sampler",
    "SamplerSpec",
    "Scene",
    "Status",
    "TableSpec",
    "build_table",
    "load",
    "load_metadata",
    "table_info",
]
