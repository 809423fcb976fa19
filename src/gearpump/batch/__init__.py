"""Batches of independent points: a content-keyed result store and the runners.

A local process pool or Dask; no pump physics.
"""
