"""Tests that kill mutants of the exact kernel (docs/robustness.md, mutation testing)."""
