"""Whole jobs: paper-figure reproduction, and later bin-picking campaigns."""
