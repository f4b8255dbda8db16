"""Layer `plots` (see ARCHITECTURE.md)."""
