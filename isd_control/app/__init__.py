"""The application layer: sweeps and their on-disk stores, report folders, plots, network drawings and the atlas report.

Import the public names from :mod:`isd_control`; the modules here are its layers
(docs/architecture.md).
"""
