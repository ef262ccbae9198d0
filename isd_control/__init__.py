"""isd_control: vehicle suspensions with inerters, on top of python-control.

The general toolbox: mechanical networks of springs, dampers and inerters, the
eccentric ball-screw inerter, the quarter car with any strut network, the ISO
8608 shaping-filter road, the RMS responses as exact H2 norms, frequency
responses and peaks, exact random-road simulation, optimization of any network,
the atlas of every series-parallel strut structure, and sweeps.
The study of the paper it started from lives in :mod:`isd_control.paper`.

Examples
--------
>>> import isd_control as isd
>>> r = isd.h2_rms("series", {"e": 0.046, "c": 1317, "p": 0.015})
>>> sorted(r.as_dict())
['body_acceleration', 'dynamic_tire_load', 'suspension_working_space']
"""

import importlib

from ._version import __version__ as __version__
from .errors import AccuracyError, AccuracyWarning, IsdError, ParameterError, ParameterTypeError, UnsupportedError

#: Where each public name lives: imported on first use (PEP 562), so that ``import
#: isd_control`` (and every command line) loads only what it uses; the modules themselves
#: import what they need.
_MODULES = {
    '.networks.network': ('Bridge', 'Damper', 'Inerter', 'Network', 'Parallel', 'Series', 'Spring', 'bridge', 'parallel', 'series'),
    '.models.inerter': ('FLYWHEEL_MASS', 'FLYWHEEL_RADIUS', 'EccentricInerter', 'inertance'),
    '.models.road': ('ISO8608_CLASSES', 'ROAD_GAINS', 'RoadModel', 'TwoTrackRoad', 'isotropic_coherence'),
    '.models.comfort': ('COMFORT_BANDS', 'WEIGHTINGS', 'RecordComfort', 'VibrationDose', 'comfort_reaction', 'record_comfort', 'vibration_dose', 'weighting_coefficients', 'weighting_filter'),
    '.models.quarter_car': ('CAR_KEYS', 'DEFAULT_VEHICLE', 'INERTER_KEYS', 'OUTPUT_UNITS', 'OUTPUTS', 'PASSIVE_DAMPING', 'QuarterCar', 'RMSResult', 'car_polynomials', 'geometry_keys'),
    '.models.halfcar': ('HALF_CAR_DEFAULTS', 'HALF_CAR_OUTPUTS', 'HalfCar', 'HalfCarRMS'),
    '.models.fullcar': ('FULL_CAR_DEFAULTS', 'FULL_CAR_OUTPUTS', 'SEAT_DEFAULTS', 'SEAT_FACTORS', 'FullCar', 'FullCarRMS'),
    '.models.layouts': ('LAYOUTS', 'admittance_car', 'as_car', 'design_list', 'get_layout', 'register_layout', 'unregister_layout'),
    '.networks.structures': ('Structure', 'compact_name', 'enumerate_networks'),
    '.networks.positive_real': ('COEFFICIENT_RTOL', 'ROUNDING_RTOL', 'PositiveRealTest', 'clean_rounding', 'positive_real'),
    '.networks.synthesis': ('Realization', 'StructureMatch', 'realize', 'simplest_realization'),
    '.numerics.h2': ('h2_rms', 'h2_variance_polynomial', 'h2_variance_statespace'),
    '.numerics.delayed': ('VehicleMonteCarlo', 'half_car_h2', 'half_car_monte_carlo'),
    '.numerics.loads': ('ElementLoad', 'ElementSpectra', 'InerterLoad', 'StrutLoads', 'element_spectra', 'strut_loads'),
    '.numerics.frequency': ('GAIN_UNITS', 'FrequencyResponse', 'half_car_frequency_response', 'Peak', 'PeakPair', 'frequency_peaks', 'frequency_response', 'natural_frequencies'),
    '.numerics.streaming': ('Simulation',),
    '.numerics.workers': ('get_workers', 'set_workers'),
    '.numerics.timedomain': ('MonteCarloRMS', 'monte_carlo_rms', 'road_response', 'simulate'),
    '.numerics.devices': ('Device', 'SemiActive'),
    '.numerics.nonlinear': ('LinearizedBacklash', 'LinearizedFriction', 'NonlinearRMS', 'linearized_backlash', 'linearized_friction', 'nonlinear_monte_carlo', 'nonlinear_response', 'skyhook_h2'),
    '.optimization.design': ('DesignSpace', 'Variable'),
    '.optimization.bound': ('PositiveRealBound', 'PositiveRealClass', 'optimize_positive_real'),
    '.optimization.fit': ('AdmittanceFit', 'fit_admittance'),
    '.optimization.objective': ('Goal', 'UnifiedObjective', 'equivalent_geometries'),
    '.optimization.certificate': ('Certificate', 'certify'),
    '.optimization.ga': ('OptimizationResult', 'optimize'),
    '.optimization.pareto': ('ParetoFront', 'pareto_front'),
    '.optimization.atlas': ('Atlas', 'AtlasEntry', 'atlas'),
    '.optimization.active': ('ActiveResult', 'ActiveTradeoff', 'active_suspension', 'active_tradeoff'),
    '.optimization.semi_active': ('SemiActiveResult', 'semi_active_suspension'),
    '.optimization.ladder': ('Ladder', 'Rung', 'ladder'),
    '.optimization.envelope': ('Envelope', 'EnvelopeDesign', 'Scenario', 'envelope_objective', 'optimize_envelope', 'regret_table'),
    '.app.ladder_report': ('ladder_plot', 'ladder_table'),
    '.app.stiffness': ('StiffnessStudy', 'stiffness_plot', 'stiffness_study'),
    '.app.sweeps': ('ROAD_AXES', 'SweepResult', 'sweep'),
    '.app.atlas_report': ('atlas_report', 'atlas_summary', 'write_atlas_report'),
    '.app.verify': ('ReportCheck', 'verify_report'),
    '.app.erosion': ('EROSION_DEFAULTS', 'DeviceDesign', 'ErosionStudy', 'design_for_friction', 'erosion_plot', 'erosion_study'),
    '.app.schematic': ('network_layout', 'network_plot'),
    '.app.plotting': ('atlas_plot', 'gain_plot', 'load_spectrum_plot', 'pareto_plot', 'sweep_plot', 'time_response_plot', 'weighting_plot'),
    '.app.explore': ('Explorer', 'explore'),
}
_WHERE = {name: module for module, names in _MODULES.items() for name in names}
#: Names kept one release as deprecated aliases: old name -> (module, new name); each use
#: warns (a DeprecationWarning attributed to the caller).
_DEPRECATED = {"HalfCarMonteCarlo": (".numerics.delayed", "VehicleMonteCarlo")}
_SUBPACKAGES = ("networks", "models", "numerics", "optimization", "app", "paper")


def __getattr__(name):
    if name in _DEPRECATED:
        module, new = _DEPRECATED[name]
        import warnings
        warnings.warn(f"isd_control.{name} is deprecated: {new}", DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module(module, __name__), new)
    module = _WHERE.get(name)
    if module is None and name in _SUBPACKAGES:
        # a layer reached as an attribute (isd.numerics.pipeline): it and its modules, as
        # an eager import of the namespace would have left them
        for m in _MODULES:
            if m.startswith(f".{name}."):
                importlib.import_module(m, __name__)
        return importlib.import_module(f".{name}", __name__)
    if module is None:
        raise AttributeError(f"module 'isd_control' has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value                 # once imported, an ordinary attribute
    return value


def __dir__():
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    "IsdError", "ParameterError", "ParameterTypeError", "UnsupportedError", "AccuracyError",
    "AccuracyWarning",
    "Network", "Spring", "Damper", "Inerter", "Series", "Parallel", "Bridge", "series", "parallel",
    "bridge",
    "positive_real", "PositiveRealTest", "clean_rounding", "ROUNDING_RTOL", "COEFFICIENT_RTOL",
    "realize", "Realization", "simplest_realization",
    "StructureMatch",
    "optimize_positive_real", "PositiveRealBound", "PositiveRealClass", "fit_admittance",
    "AdmittanceFit",
    "EccentricInerter", "inertance", "FLYWHEEL_MASS", "FLYWHEEL_RADIUS",
    "RoadModel", "ISO8608_CLASSES", "ROAD_GAINS", "TwoTrackRoad", "isotropic_coherence",
    "QuarterCar", "car_polynomials", "geometry_keys", "OUTPUTS", "OUTPUT_UNITS",
    "DEFAULT_VEHICLE", "PASSIVE_DAMPING", "CAR_KEYS", "INERTER_KEYS",
    "LAYOUTS", "register_layout", "unregister_layout", "get_layout", "as_car", "admittance_car",
    "design_list",
    "RMSResult", "h2_rms", "h2_variance_polynomial", "h2_variance_statespace",
    "HalfCar", "HalfCarRMS", "HALF_CAR_OUTPUTS", "HALF_CAR_DEFAULTS", "half_car_h2",
    "FullCar", "FullCarRMS", "FULL_CAR_OUTPUTS", "FULL_CAR_DEFAULTS", "SEAT_DEFAULTS", "SEAT_FACTORS",
    "half_car_frequency_response", "half_car_monte_carlo", "VehicleMonteCarlo",
    "WEIGHTINGS", "weighting_filter", "weighting_coefficients", "COMFORT_BANDS",
    "comfort_reaction", "VibrationDose", "vibration_dose", "RecordComfort", "record_comfort",
    "ElementLoad", "InerterLoad", "StrutLoads", "strut_loads", "ElementSpectra",
    "element_spectra", "load_spectrum_plot",
    "FrequencyResponse", "frequency_response", "Peak", "PeakPair", "frequency_peaks",
    "natural_frequencies", "GAIN_UNITS",
    "DesignSpace", "Variable", "Goal", "UnifiedObjective", "equivalent_geometries", "OptimizationResult", "Certificate",
    "optimize", "certify", "ParetoFront", "pareto_front", "active_suspension", "ActiveResult",
    "active_tradeoff", "ActiveTradeoff",
    "semi_active_suspension", "SemiActiveResult", "ladder", "Ladder", "Rung", "ladder_table",
    "Scenario", "Envelope", "EnvelopeDesign", "envelope_objective", "optimize_envelope",
    "regret_table", "stiffness_study", "stiffness_plot", "StiffnessStudy",
    "ladder_plot",
    "get_workers", "set_workers",
    "Simulation", "simulate", "road_response", "monte_carlo_rms", "MonteCarloRMS",
    "Device", "NonlinearRMS", "nonlinear_monte_carlo", "nonlinear_response",
    "LinearizedFriction", "linearized_friction", "LinearizedBacklash", "linearized_backlash",
    "SemiActive", "skyhook_h2",
    "ErosionStudy", "erosion_study", "erosion_plot", "EROSION_DEFAULTS", "DeviceDesign",
    "design_for_friction",
    "SweepResult", "sweep", "ROAD_AXES",
    "Structure", "enumerate_networks", "compact_name", "Atlas", "AtlasEntry", "atlas",
    "atlas_summary", "write_atlas_report", "atlas_report", "verify_report", "ReportCheck", "network_layout", "network_plot",
    "gain_plot", "time_response_plot", "pareto_plot", "sweep_plot", "atlas_plot",
    "weighting_plot", "explore", "Explorer",
]
