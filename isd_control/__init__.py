"""isd_control: quarter-car suspensions with inerters, on top of python-control.

The eccentric ball-screw inerter of the paper, mechanical networks of
springs, dampers and inerters, the quarter car with any strut network, the
ISO 8608 shaping-filter road and the RMS responses as exact H2 norms.

Examples
--------
>>> import isd_control as isd
>>> r = isd.h2_rms("series", {"e": 0.046, "c": 1317, "p": 0.015})
>>> sorted(r.as_dict())
['body_acceleration', 'dynamic_tire_load', 'suspension_working_space']
"""

from .errors import ParameterError, ParameterTypeError
from .network import Damper, Inerter, Network, Parallel, Series, Spring, parallel, series
from .inerter import EccentricInerter, inertance, FLYWHEEL_MASS, FLYWHEEL_RADIUS
from .road import ISO8608_CLASSES, ROAD_GAINS, RoadModel
from .quarter_car import (CAR_KEYS, INERTER_KEYS, OUTPUT_UNITS, OUTPUTS, PASSIVE_DAMPING,
                          TABLE1, QuarterCar, car_polynomials)
from .layouts import LAYOUTS, as_car, design_list, get_layout, register_layout
from .h2 import RMSResult, h2_rms, h2_variance_polynomial, h2_variance_statespace
from .frequency import (GAIN_UNITS, FrequencyResponse, Peak, PeakPair, frequency_peaks,
                        frequency_response, natural_frequencies)
from .paper import (PAPER_DESIGNS, PAPER_INERTANCE, PAPER_TABLE4, PAPER_TABLE5, format_table4,
                    format_table5, table4_comparison, table5_comparison, paper_objective,
                    optimization_tables, format_optimization_tables, section5_study,
                    section5_findings, peak_deficits)
from .optimization import (PAPER_BOUNDS, PUNISHMENT, Certificate, OptimizationResult, ParetoFront,
                       UnifiedObjective, certify, equivalent_geometries, optimize, pareto_front)
from .timedomain import MonteCarloRMS, Simulation, monte_carlo_rms, road_response, simulate
from .sweeps import ROAD_AXES, SweepResult, sweep
from .plotting import (EXTRA_ECCENTRICITIES, eccentricity_gain_plot, gain_plot,
                       paper_time_figures, pareto_plot, sweep_plot,
                       time_response_plot)

__version__ = "0.1.0"

__all__ = [
    "ParameterError", "ParameterTypeError",
    "Network", "Spring", "Damper", "Inerter", "Series", "Parallel", "series", "parallel",
    "EccentricInerter", "inertance", "FLYWHEEL_MASS", "FLYWHEEL_RADIUS",
    "RoadModel", "ISO8608_CLASSES", "ROAD_GAINS",
    "QuarterCar", "car_polynomials", "OUTPUTS", "OUTPUT_UNITS", "TABLE1", "PASSIVE_DAMPING",
    "CAR_KEYS", "INERTER_KEYS",
    "LAYOUTS", "register_layout", "get_layout", "as_car", "design_list",
    "RMSResult", "h2_rms", "h2_variance_polynomial", "h2_variance_statespace",
    "FrequencyResponse", "frequency_response", "Peak", "PeakPair", "frequency_peaks",
    "natural_frequencies", "GAIN_UNITS",
    "PAPER_DESIGNS", "PAPER_INERTANCE", "PAPER_TABLE4", "PAPER_TABLE5", "table4_comparison",
    "format_table4", "table5_comparison", "format_table5", "paper_objective",
    "optimization_tables", "format_optimization_tables", "section5_study", "section5_findings",
    "peak_deficits",
    "PAPER_BOUNDS", "PUNISHMENT", "UnifiedObjective", "OptimizationResult", "Certificate",
    "optimize", "certify", "equivalent_geometries", "ParetoFront", "pareto_front",
    "Simulation", "simulate", "road_response", "monte_carlo_rms", "MonteCarloRMS",
    "SweepResult", "sweep", "ROAD_AXES",
    "gain_plot", "eccentricity_gain_plot", "EXTRA_ECCENTRICITIES", "time_response_plot",
    "paper_time_figures", "pareto_plot", "sweep_plot",
]
