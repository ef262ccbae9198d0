"""The model layer: mechanical networks, the eccentric inerter, the road, the ISO 2631-1 weightings, the vehicle protocol and its vehicles (quarter car, half car), the layout registry and the atlas's structures.

Import the public names from :mod:`isd_control`; the modules here are its layers
(docs/architecture.md).
"""
