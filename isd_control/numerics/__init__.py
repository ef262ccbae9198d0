"""The numerics layer: RMS values as H2 norms (the recursion, the exact and python-control routes, the batch pipeline, the delayed-road route), frequency responses, exact simulation and Monte Carlo, strut loads.

Import the public names from :mod:`isd_control`; the modules here are its layers
(docs/architecture.md).
"""
