"""The paper's published numbers and designs, as data: each value written once, here.

Source: "Optimal Design and Dynamic Performance Analysis of Vehicle Suspension
Employing an Eccentric Inerter" (Shock and Vibration), Tables 1-5, section 3.1
and eq. (10)-(11).

This module imports nothing else of the package, so every module may read it
without an import circle: the general toolbox takes its defaults from it (the
Table 1 vehicle and flywheel, the default layouts' designs, the road filter
pole, the bounds and punishment of eq. (11)), and :mod:`isd_control.paper`
re-exports it beside the comparisons built on it.

Examples
--------
>>> from isd_control import paper_data
>>> paper_data.TABLE1["ms"], paper_data.PAPER_DESIGNS["series"]["c"]
(320.0, 1317.0)
"""

from types import MappingProxyType

__all__ = ["TABLE1", "PASSIVE_DAMPING", "PAPER_DESIGNS", "PAPER_INERTANCE", "PAPER_TABLE4",
           "PAPER_TABLE5", "PAPER_BOUNDS", "PUNISHMENT", "ROAD_CUTOFF", "EQ10_NOISE_FACTOR",
           "GA_POPULATION", "GA_STALL_GENERATIONS"]

#: Table 1: sprung and unsprung mass ms, mu [kg], suspension and tire stiffness k, kt
#: [N/m], flywheel mass m [kg] and radius r [m].
TABLE1 = MappingProxyType({"ms": 320.0, "mu": 45.0, "k": 22000.0, "kt": 190000.0,
                           "m": 0.4, "r": 0.1})

#: Passive damping [N s/m]. Not stated in the paper: *inferred*, since 1000 N s/m
#: reproduces its passive RMS values (Table 4) within 2 %.
PASSIVE_DAMPING = 1000.0

#: Designs: the passive car (c inferred), Table 2 (series optimum), Table 3 (parallel
#: optimum); e, p [m], c [N s/m].
PAPER_DESIGNS = MappingProxyType({
    "passive": MappingProxyType({"c": PASSIVE_DAMPING}),
    "series": MappingProxyType({"e": 0.046, "c": 1317.0, "p": 0.015}),
    "parallel": MappingProxyType({"e": 0.0064, "c": 1959.0, "p": 0.026}),
})

#: Inertance b [kg] as printed in Tables 2-3 (eq. (2) at the rounded e, p differs).
PAPER_INERTANCE = MappingProxyType({"series": 492.0, "parallel": 117.0})

#: Table 4: RMS body acceleration [m/s²], working space [m], tire load [N].
PAPER_TABLE4 = MappingProxyType({
    "passive": MappingProxyType({"body_acceleration": 1.3096, "suspension_working_space": 0.0130,
                                 "dynamic_tire_load": 900.47}),
    "series": MappingProxyType({"body_acceleration": 1.2834, "suspension_working_space": 0.0117,
                                "dynamic_tire_load": 822.61}),
    "parallel": MappingProxyType({"body_acceleration": 3.0559, "suspension_working_space": 0.0093,
                                  "dynamic_tire_load": 1459.12}),
})

#: Table 5: (low, high) peak gains per unit road displacement, conventional and
#: series ISD, and the printed improvement [%].
PAPER_TABLE5 = MappingProxyType({
    "body_acceleration": MappingProxyType({"passive": (200.709, 611.320),
                                           "series": (143.170, 596.701),
                                           "improvement_percent": (28.7, 2.4)}),
    "suspension_working_space": MappingProxyType({"passive": (2.725, 2.765),
                                                  "series": (2.176, 2.166),
                                                  "improvement_percent": (20.1, 21.7)}),
    "dynamic_tire_load": MappingProxyType({"passive": (66565.7, 554541.0),
                                           "series": (48330.8, 450385.0),
                                           "improvement_percent": (27.4, 18.8)}),
})

#: Bounds of the design X = [e (m), c (N s/m), p (m)], section 3.1: (lower, upper).
PAPER_BOUNDS = ((0.0, 0.0, 0.005), (0.1, 4000.0, 0.03))

#: The punishment of eq. (11) for a design worse than passive in any RMS value.
PUNISHMENT = 100.0

#: Low-cut coefficient of the road filter of eq. (10) [1/m]: pole a = 0.111 v.
ROAD_CUTOFF = 0.111

#: The printed eq. (10): dz_r/dt = -0.111 [v z_r + 40 sqrt(Gq v) w]; the factor 40 of the
#: noise term (ten times too large, see :mod:`isd_control.models.road`).
EQ10_NOISE_FACTOR = 40.0

#: The paper's GA: population 40, stop after 200 generations without improvement.
GA_POPULATION = 40
GA_STALL_GENERATIONS = 200
