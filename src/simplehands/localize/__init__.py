"""Layer `localize` (see ARCHITECTURE.md)."""
