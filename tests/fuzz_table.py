"""The public functions' keywords and cheap valid calls, for the keyword fuzz (tests/test_fuzz.py).

Each entry: a name, a function ``call(**kw)`` making a cheap valid call with the keyword
arguments given on top, and the keywords to fuzz. Paths (``store``, ``out``) and Dask
``client`` are left to their own tests (tests/test_faults.py, tests/test_sweep.py).
"""

import numpy as np

import isd_control as isd

HALF = isd.HalfCar("passive", "passive")
_TF = __import__("control").tf([1000.0, 22000.0], [1.0, 0.0])          # c + k/s
OBJECTIVE = isd.UnifiedObjective("series")


def _sweep_result():
    return isd.sweep("passive", c=[1000.0, 2000.0], k=[2e4, 3e4])


def _erosion(cache=[]):
    """One small erosion study for the plot's fuzz (computed once)."""
    if not cache:
        cache.append(isd.erosion_study(friction=(0.0,), coupling=(1e5,), monte_carlo=False))
    return cache[0]


def _plot(fn):
    def call(**kw):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        try:
            return fn(**kw)
        finally:
            plt.close("all")
    return call


def _workers_block(**kw):
    """A `set_workers` block entered and left (the context variable restored)."""
    with isd.set_workers(**{"workers": 2, **kw}):
        return isd.get_workers()


#: name -> (call, keywords, slow)
TABLE = {
    "h2_rms": (lambda **kw: isd.h2_rms("series", **kw),
               ["params", "road", "method", "lyap_method", "weighting", "workers", "points"], False),
    "h2_rms half": (lambda **kw: isd.h2_rms(HALF, **kw),
                    ["params", "road", "method", "lyap_method", "weighting", "workers", "points"],
                    False),
    "half_car_h2": (lambda **kw: isd.half_car_h2(HALF, **kw),
                    ["params", "road", "method", "points", "weighting", "workers"], False),
    "set_workers": (_workers_block, ["workers"], False),
    "half_car_frequency_response": (lambda **kw: isd.half_car_frequency_response(HALF, **kw),
                                    ["params", "omega", "hz", "v"], False),
    "half_car_monte_carlo": (lambda **kw: isd.half_car_monte_carlo(
        HALF, **{"duration": 20.0, "n_replicates": 2, **kw}),
        ["params", "road", "duration", "steps_per_delay", "seed", "n_replicates"], True),
    "frequency_response": (lambda **kw: isd.frequency_response("series", **kw),
                           ["params", "omega", "hz", "weighting", "v", "tracks"], False),
    "frequency_response full": (lambda **kw: isd.frequency_response(
        isd.FullCar("series", "passive"), **{"omega": [1.0, 10.0], **kw}),
        ["params", "omega", "hz", "weighting", "v", "tracks"], False),
    "frequency_peaks": (lambda **kw: isd.frequency_peaks("series", **kw),
                        ["params", "f_min", "f_max", "n_grid", "weighting", "v", "tracks"], False),
    "frequency_peaks half": (lambda **kw: isd.frequency_peaks(HALF, **{"n_grid": 200, **kw}),
                             ["params", "f_min", "f_max", "n_grid", "weighting", "v", "tracks"],
                             True),
    "natural_frequencies": (lambda **kw: isd.natural_frequencies("series", **kw), ["params"],
                            False),
    "strut_loads": (lambda **kw: isd.strut_loads("series", **kw), ["params", "road"], False),
    "element_spectra": (lambda **kw: isd.element_spectra("series", **kw),
                        ["params", "road", "frequency"], False),
    "exceedance_rate": (lambda **kw: isd.strut_loads("series")["b"].exceedance_rate(
        **{"speed": 10.0, **kw}), ["speed"], False),
    "comfort_reaction": (lambda **kw: isd.comfort_reaction(**{"a_w": 0.5, **kw}), ["a_w"], False),
    "vibration_dose": (lambda **kw: isd.vibration_dose(**{"a_w": 0.5, "duration": 60.0, **kw}),
                       ["a_w", "duration"], False),
    "record_comfort": (lambda **kw: isd.record_comfort(**{"a_w": np.sin(np.arange(400.0)),
                                                          "dt": 0.01, **kw}),
                       ["a_w", "dt", "window"], False),
    "weighting_filter": (lambda **kw: isd.weighting_filter(**{"name": "Wk", **kw}), ["name"],
                         False),
    "inertance": (lambda **kw: isd.inertance(**{"e": 0.01, "p": 0.01, **kw}),
                  ["e", "p", "m", "r"], False),
    "EccentricInerter": (lambda **kw: isd.EccentricInerter(**{"e": 0.01, "p": 0.01, **kw}),
                         ["e", "p", "m", "r"], False),
    "RoadModel": (lambda **kw: isd.RoadModel(**kw), ["gq", "v", "n0", "cutoff", "gain"], False),
    "TwoTrackRoad": (lambda **kw: isd.TwoTrackRoad(**kw), ["road", "coherence"], False),
    # the vehicles, built and evaluated (a value a constructor accepts must compute)
    "FullCar": (lambda **kw: isd.h2_rms(isd.FullCar(**{"front": "passive", "rear": "series", **kw})),
                ["front", "rear", "defaults", "name", "seat"], False),
    "HalfCar": (lambda **kw: isd.h2_rms(isd.HalfCar(**{"front": "passive", "rear": "series", **kw})),
                ["front", "rear", "defaults", "name"], False),
    "isotropic_coherence": (lambda **kw: isd.isotropic_coherence(**{"x": 1.0, **kw}), ["x"],
                            False),
    "Device": (lambda **kw: isd.Device(**kw),
               ["friction", "friction_viscous", "friction_velocity", "backlash", "coupling",
                "stop_travel", "stop_stiffness", "rebound_ratio", "smoothing"], False),
    "nonlinear_response": (lambda **kw: isd.nonlinear_response(
        "series", **{"t": np.linspace(0.0, 0.5, 251), "zr": np.linspace(0.0, 0.01, 251), **kw}),
        ["params", "device", "t", "zr", "control"], False),
    "nonlinear_monte_carlo": (lambda **kw: isd.nonlinear_monte_carlo(
        "series", **{"duration": 0.5, "dt": 2e-3, "n_replicates": 2, "settle": 0.1, **kw}),
        ["params", "device", "road", "duration", "dt", "seed", "n_replicates", "settle",
         "control"], True),
    "linearized_friction": (lambda **kw: isd.linearized_friction(
        **{"device": isd.Device(friction=40.0), **kw}),
        ["params", "device", "road", "tol", "max_iterations"], False),
    "linearized_backlash": (lambda **kw: isd.linearized_backlash(
        **{"device": isd.Device(backlash=5e-4, coupling=2e6), **kw}),
        ["params", "device", "road", "tol", "max_iterations"], False),
    "SemiActive": (lambda **kw: isd.SemiActive(**{"law": "skyhook", **kw}),
                   ["law", "mode", "gain", "c_min", "c_max", "b_min", "b_max", "velocity"], False),
    "skyhook_h2": (lambda **kw: isd.skyhook_h2(**kw), ["params", "gain", "road"], False),
    "erosion_study": (lambda **kw: isd.erosion_study(
        **{"friction": (0.0, 50.0), "coupling": (1e5,), "monte_carlo": False, **kw}),
        ["params", "road", "friction", "coupling", "backlash", "stop_travel", "monte_carlo",
         "duration", "dt", "seed", "n_replicates", "progress", "workers"], True),
    "design_for_friction": (lambda **kw: isd.design_for_friction(
        **{"friction": 30.0, "bounds": {"b": (400.0, 600.0), "c": (1200.0, 1400.0)}, "n_grid": 2,
           **kw}), ["friction", "params", "road", "bounds", "n_grid"], True),
    "erosion_plot": (_plot(lambda **kw: isd.erosion_plot(_erosion(), **kw)), ["axes"], False),
    "simulate": (lambda **kw: isd.simulate(["passive"], **{"duration": 5.0, **kw}),
                 ["road", "duration", "dt", "seed", "n_replicates", "outputs", "decimate",
                  "weighting"], False),
    "monte_carlo_rms": (lambda **kw: isd.monte_carlo_rms(
        "passive", **{"duration": 20.0, "n_replicates": 2, **kw}),
        ["params", "road", "duration", "dt", "seed", "n_replicates", "weighting"], False),
    "sweep": (lambda **kw: isd.sweep("passive", **{"c": [1000.0, 2000.0], **kw}),
              ["base_params", "road", "chunk_size", "progress", "weighting", "c"], False),
    "optimize": (lambda **kw: isd.optimize("series", **{"stall_generations": 2,
                                                        "max_generations": 3,
                                                        "certify_result": False, **kw}),
                 ["params", "bounds", "road", "pop_size", "stall_generations", "max_generations",
                  "tol", "seed", "certify_result", "progress", "variables", "objective",
                  "algorithm", "weighting", "limits"], True),
    "certify": (lambda **kw: isd.certify(OBJECTIVE, **{"n_starts": 2, "n_samples": 64, **kw}),
                ["n_starts", "n_samples", "seed"], True),
    "pareto_front": (lambda **kw: isd.pareto_front("series", **{"pop_size": 8,
                                                                "n_generations": 2, **kw}),
                     ["params", "bounds", "road", "pop_size", "n_generations", "seed",
                      "progress"], True),
    "atlas": (lambda **kw: isd.atlas(1, **kw), ["objective", "bounds", "max_inerters", "params",
                                                "road", "seed", "progress", "weighting",
                                                "limits"], True),
    "positive_real": (lambda **kw: isd.positive_real(**{"Y": ([1.0, 1.0], [1.0, 2.0]), **kw}),
                      ["Y", "values", "rtol"], False),
    "realize": (lambda **kw: isd.realize(**{"Y": ([1.0, 1.0], [1.0, 2.0]), **kw}),
                ["Y", "values", "form", "rtol"], False),
    "admittance_car": (lambda **kw: isd.admittance_car(**{"Y": _TF, **kw}), ["Y", "rtol"], False),
    "clean_rounding": (lambda **kw: isd.clean_rounding(**{"num": [1.0, 1.0], "den": [1.0, 2.0],
                                                          **kw}), ["num", "den", "rtol"], False),
    "verify_report": (lambda **kw: isd.verify_report(**{"folder": ".", **kw}), ["folder"], False),
    "simplest_realization": (lambda **kw: isd.simplest_realization(**{
        "Y": "1000 + 22000/s", "max_elements": 2, "starts": 1, **kw}),
        ["Y", "values", "max_elements", "max_inerters", "seed", "starts", "rtol"], True),
    "Scenario": (lambda **kw: isd.Scenario(**{"name": "a", **kw}),
                 ["name", "params", "road", "weight"], False),
    "envelope_objective": (lambda **kw: isd.envelope_objective(**{
        "layout": "series", "envelope": [isd.Scenario("a")], **kw})([0.046, 1317.0, 0.015]),
        ["layout", "envelope", "kind", "variables", "objective", "weighting"], False),
    "optimize_envelope": (lambda **kw: isd.optimize_envelope(**{
        "layout": "series", "envelope": [isd.Scenario("a")], "maxiter": 1, "popsize": 5,
        "own": False, **kw}),
        ["layout", "envelope", "kind", "variables", "objective", "weighting", "own", "seed",
         "maxiter", "popsize"], False),
    "stiffness_study": (lambda **kw: isd.stiffness_study(**{
        "stiffnesses": [6e4], "structures": (), "indices": ("J1",), **kw}),
        ["stiffnesses", "scenario", "structures", "indices", "bounds", "seed", "progress"], True),
    "optimize_positive_real": (lambda **kw: isd.optimize_positive_real(**{
        "degree": 1, "maxiter": 2, "popsize": 5, "starts": 0, "atlas": None, **kw}),
        ["layout_or_car", "degree", "objective", "params", "road", "b_max", "seed", "maxiter",
         "popsize", "starts", "progress", "weighting", "limits", "atlas"], True),
    "active_suspension": (lambda **kw: isd.active_suspension(**{
        "car": "passive", "weights": {"body_acceleration": 1.0, "dynamic_tire_load": 1.0,
                                      "suspension_working_space": 1.0},
        **kw}), ["car", "params", "road", "feedback", "preview", "weights", "objective",
                 "force_weight", "sensor_noise", "preview_step"], False),
    "active_tradeoff": (lambda **kw: isd.active_tradeoff(**{"weights": [0.5, 2.0], **kw}),
                        ["car", "params", "road", "against", "weights", "fixed", "feedback",
                         "force_weight"], False),
    "semi_active_suspension": (lambda **kw: isd.semi_active_suspension(**{
        "weights": {"body_acceleration": 1.0, "dynamic_tire_load": 1.0,
                    "suspension_working_space": 1.0}, "duration": 0.5, "n_replicates": 2,
        **kw}), ["params", "road", "c_min", "c_max", "weights", "objective", "duration",
                 "dt", "n_replicates", "seed"], True),
    "fit_admittance": (lambda **kw: isd.fit_admittance(**{
        "frequency": np.logspace(0, 2, 8), "response": 1000.0 + 2.2e4 / (1j * np.logspace(0, 2, 8)),
        "degree": 1, "starts": 1, **kw}),
        ["frequency", "response", "degree", "kind", "static_stiffness", "seed", "starts"], True),
    "enumerate_networks": (lambda **kw: isd.enumerate_networks(**{"n": 2, **kw}),
                           ["n", "max_inerters"], False),
    "Goal": (lambda **kw: isd.Goal(**kw), ["kind", "weights", "index", "outputs"], False),
    "UnifiedObjective": (lambda **kw: isd.UnifiedObjective("series", **kw),
                         ["params", "road", "bounds", "variables", "goal", "weighting",
                          "limits"], False),
    "DesignSpace": (lambda **kw: isd.DesignSpace(**{"layout": "series", "variables": {
        "c": (100.0, 4000.0)}, **kw}), ["variables", "params"], False),
    "equivalent_geometries": (lambda **kw: isd.equivalent_geometries(**{"b": 500.0, **kw}),
                              ["b", "bounds", "n", "m", "r"], False),
    "QuarterCar": (lambda **kw: isd.QuarterCar(isd.get_layout("series").strut, **kw),
                   ["defaults", "name", "description", "eccentric"], False),
    "design_list": (lambda **kw: isd.design_list(**{"designs": ["passive"], **kw}), ["designs"],
                    False),
    "Spring": (lambda **kw: isd.Spring(**kw), ["k"], False),
    "Damper": (lambda **kw: isd.Damper(**kw), ["c"], False),
    "Inerter": (lambda **kw: isd.Inerter(**kw), ["b"], False),
    "gain_plot": (_plot(lambda **kw: isd.gain_plot(["passive"], **kw)),
                  ["omega", "hz", "responses", "logy"], True),
    "network_plot": (_plot(lambda **kw: isd.network_plot(isd.get_layout("series").strut, **kw)),
                     ["title", "terminals"], True),
    "weighting_plot": (_plot(lambda **kw: isd.weighting_plot(["passive"], **kw)),
                       ["weighting", "omega"], True),
    "sweep_plot": (_plot(lambda **kw: isd.sweep_plot(_sweep_result(), **{
        "name": "body_acceleration", **kw})), ["name", "kind", "mark", "levels"], True),
    "explore": (lambda **kw: isd.explore("passive", **{"plot": False, **kw}),
                ["params", "vehicle", "weighting", "variables", "goal", "road", "by", "plot"], True),
}

#: Values no keyword should take silently, and some that many take: each outcome must be a
#: named error or a valid result.
JUNK = [float("nan"), float("inf"), -float("inf"), -1.0, 0.0, 1e300, -1, 0, 1, 10**30, True,
        False, np.bool_(True), None, "", "no", "abc", 1 + 1j, [1.0, 2.0], [], [[1.0], [2.0, 3.0]],
        np.array([1.0, 2.0]), np.array([]), {}, {"x": 1}, (1.0,), object(), b"x"]
