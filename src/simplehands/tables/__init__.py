"""Layer `tables` (see ARCHITECTURE.md)."""
