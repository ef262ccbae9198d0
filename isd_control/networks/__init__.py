"""The network layer: the theory of one-port mechanical networks of springs, dampers and
inerters, apart from any vehicle: the networks and their admittances (:mod:`.network`), the
positive-real test (:mod:`.positive_real`), synthesis of a network for a positive-real
admittance (:mod:`.synthesis`) and the enumeration of series-parallel structures
(:mod:`.structures`).

Import the public names from :mod:`isd_control`; the modules here are its layers
(docs/architecture.md).
"""
