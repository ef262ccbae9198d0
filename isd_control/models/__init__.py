"""The model layer: the eccentric inerter, the road, the ISO 2631-1 weightings, the vehicle protocol and its vehicles (quarter car, half car, full car), their shared realizations and the layout registry (the networks themselves: :mod:`isd_control.networks`).

Import the public names from :mod:`isd_control`; the modules here are its layers
(docs/architecture.md).
"""
