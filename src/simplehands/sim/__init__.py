"""Layer `sim` (see ARCHITECTURE.md)."""
