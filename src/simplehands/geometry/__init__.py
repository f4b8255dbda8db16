"""Layer `geometry` (see ARCHITECTURE.md)."""
