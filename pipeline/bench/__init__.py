"""Benchmarks in parts (make bench): python -m pipeline.bench --parts 1,2,3,4."""
