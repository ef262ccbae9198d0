"""The optimization layer: design spaces, objectives, the GA and differential evolution, certificates, Pareto fronts and the structure atlas.

Import the public names from :mod:`isd_control`; the modules here are its layers
(docs/architecture.md).
"""
