"""Grasp-table generators: ``sample(spec, sample_id, *, rng) -> row`` functions."""
