"""Layer `hands` (see ARCHITECTURE.md)."""
