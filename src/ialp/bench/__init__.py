"""Benchmarks: figures printed by `ialp bench ...`."""
