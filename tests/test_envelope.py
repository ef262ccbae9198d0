"""Design for the envelope: scenarios as data, the worst case and the mean over them, each
scenario's own optimum and the regret, checked against routes that do not share the code."""

import json

import numpy as np
import pytest

import isd_control as isd
from isd_control.optimization.envelope import (Envelope, Scenario, envelope_objective,
                                               optimize_envelope, regret_table)
from isd_control.optimization.objective import FEASIBILITY_TOL

BC = {"b": (50.0, 5000.0), "c": (0.0, 4000.0)}
# three load cases (Table 1's sprung mass 320 kg, an empty and a loaded car) at two speeds
LOADS = {"empty": 280.0, "design": 320.0, "loaded": 420.0}


@pytest.fixture(scope="module")
def envelope():
    return Envelope.grid(loads=LOADS, speeds=(15.0, 30.0))


@pytest.fixture(scope="module")
def worst(envelope):
    return optimize_envelope("series", envelope, kind="worst", variables=BC)


def _eq11_by_hand(layout, design, scenario):
    """J of eq. (11) in one scenario from h2_rms alone: the ratios to that scenario's
    passive car (c = 1000 N s/m), their sum, 100 more where any exceeds 1."""
    rms = isd.h2_rms(layout, {**scenario.params, **design}, scenario.road).as_array()
    passive = isd.h2_rms("passive", {**scenario.params, "c": 1000.0}, scenario.road).as_array()
    r = rms / passive
    return float(r.sum() + (100.0 if np.any(r > 1 + FEASIBILITY_TOL) else 0.0))


def test_numpy_numbers_are_numbers():
    s = Scenario("a", {"ms": np.int64(300), "k": np.float32(2.2e4)}, weight=np.int64(2))
    assert s.params == {"ms": 300.0, "k": float(np.float32(2.2e4))} and s.weight == 2.0
    assert all(type(v) is float for v in s.params.values())


def test_the_grid_crosses_loads_speeds_and_classes():
    env = Envelope.grid(loads={"a": 300.0, "b": 400.0}, speeds=(10.0, 20.0, 30.0),
                        road_classes=("B", "C"))
    assert len(env.scenarios) == 12 and len(set(env.names)) == 12
    s = env.scenarios[-1]
    assert s.params == {"ms": 400.0} and s.road == isd.RoadModel.iso8608("C", v=30.0)
    assert env.weights.sum() == pytest.approx(1.0, rel=1e-15)


def test_per_scenario_j_is_eq11_by_hand_on_each_scenarios_own_passive_car(envelope, worst):
    for s in envelope.scenarios:
        assert worst.per_scenario[s.name] == pytest.approx(
            _eq11_by_hand("series", worst.x, s), rel=1e-12)
        R = np.array(list(worst.ratios[s.name].values()))
        assert worst.feasible[s.name] == bool(np.all(R <= 1 + FEASIBILITY_TOL))
    assert worst.objective == max(worst.per_scenario.values())


def test_the_worst_case_optimum_is_below_every_own_optimum_used_for_all(envelope, worst):
    # min-max: each scenario's own optimum, used in every scenario, is no better in its
    # worst case (here every own optimum but the binding one breaks a constraint elsewhere);
    # and no scenario's own optimum is beaten there by the robust design (regret >= 0).
    # Tolerance: both searches end within ~1e-9 of J (Nelder-Mead's fatol 1e-13 on a
    # smooth max of smooth functions; a flat direction of J moves the design, not J)
    rows = regret_table(worst)
    robust = rows[0]
    assert robust["design"] == "robust (worst)"
    for row in rows[1:]:
        assert robust["worst"] <= row["worst"] + 1e-8, row["design"]
    for name, r in worst.regret.items():
        assert r >= -1e-8, name
    # the own optima broken elsewhere are those with a punished J in the table
    assert worst.broken_elsewhere == tuple(
        r["design"].removeprefix("own optimum of ") for r in rows[1:] if r["worst"] >= 100.0)
    # the worst case is at least the largest of the scenarios' own optima (a lower bound)
    assert worst.objective >= max(j for _, j in worst.own.values()) - 1e-8
    assert all(worst.feasible.values())
    # the own optima are each scenario's eq. (11) values, recomputed by hand
    for s in envelope.scenarios:
        d, j = worst.own[s.name]
        assert j == pytest.approx(_eq11_by_hand("series", d, s), rel=1e-12)


def test_the_mean_optimum_is_below_every_own_optimum_on_the_mean(envelope):
    res = optimize_envelope("series", envelope, kind="mean", variables=BC)
    rows = regret_table(res)
    for row in rows[1:]:
        assert rows[0]["mean"] <= row["mean"] + 1e-8, row["design"]
    by_hand = np.mean([_eq11_by_hand("series", res.x, s) for s in envelope.scenarios])
    assert res.objective == pytest.approx(by_hand, rel=1e-12)       # equal weights


def test_one_scenario_is_the_packages_own_optimizer():
    # a second optimizer (pymoo's GA, then its multi-start certificate) on the same problem:
    # the same J (the GA alone ended 2.6e-5 above, at 2.788394; the certificate is the
    # package's optimum)
    one = optimize_envelope("series", [Scenario("Table 1")], variables=BC, own=False)
    ref = isd.optimize("series", variables=BC, seed=0).certificate
    # both end on the flat optimum within ~1e-9 of J
    assert one.objective == pytest.approx(ref.objective, rel=1e-8)


def test_a_file_in_toml_or_json_is_the_same_envelope(tmp_path):
    want = Envelope((Scenario("empty, town", {"ms": 280.0}, isd.RoadModel.iso8608("B", v=12.0)),
                     Scenario("loaded, motorway", {"ms": 420.0}, isd.RoadModel.iso8608("C", v=33.0),
                              weight=2.0),
                     Scenario("literature", {"ms": 250.0, "mu": 35.0, "k": 6e4, "kt": 1.5e5},
                              isd.RoadModel.white_velocity(5e-7, v=25.0))))
    toml = tmp_path / "envelope.toml"
    toml.write_text('''
[[scenario]]
name = "empty, town"
params = { ms = 280.0 }
road = { road_class = "B", v = 12.0 }

[[scenario]]
name = "loaded, motorway"
params = { ms = 420.0 }
road = { road_class = "C", v = 33.0 }
weight = 2.0

[[scenario]]
name = "literature"
params = { ms = 250.0, mu = 35.0, k = 6e4, kt = 1.5e5 }
road = { kappa = 5e-7, v = 25.0 }
''', encoding="utf-8")
    assert Envelope.from_file(toml) == want
    data = {"scenario": [
        {"name": "empty, town", "params": {"ms": 280.0}, "road": {"road_class": "B", "v": 12.0}},
        {"name": "loaded, motorway", "params": {"ms": 420.0},
         "road": {"road_class": "C", "v": 33.0}, "weight": 2.0},
        {"name": "literature", "params": {"ms": 250.0, "mu": 35.0, "k": 6e4, "kt": 1.5e5},
         "road": {"kappa": 5e-7, "v": 25.0}}]}
    js = tmp_path / "envelope.json"
    js.write_text(json.dumps(data), encoding="utf-8")
    assert Envelope.from_file(js) == want
    np.testing.assert_allclose(want.weights, [0.25, 0.5, 0.25], rtol=1e-15)
    # a path is an envelope wherever one is taken
    f = envelope_objective("series", js, kind="mean")
    J, per = f([0.046, 1317.0, 0.015])
    assert J == pytest.approx(per @ np.array([0.25, 0.5, 0.25]), rel=1e-15)


def test_a_scenario_of_weight_zero_counts_in_the_worst_case_only():
    # an unbounded J (c = 0: the passive car's body mode undamped) in a scenario of weight 0
    # leaves the mean finite (inf x 0 would be NaN) and makes the worst case inf
    env = [Scenario("a"), Scenario("b", {"ms": 400.0}, weight=0.0)]
    mean = envelope_objective("passive", env, kind="mean", variables={"c": (0.0, 4000.0)})
    J, per = mean([1000.0])
    assert J == per[0] and np.isfinite(J)
    worst = envelope_objective("passive", env, variables={"c": (0.0, 4000.0)})
    assert worst([0.0])[0] == np.inf
    assert not np.isnan(mean([0.0])[0])


@pytest.mark.parametrize("make, match", [
    (lambda: Scenario("x", {"zz": 1.0}), "x.params.zz"),
    (lambda: Scenario("x", {"ms": -1.0}), "x.params.ms"),
    (lambda: Scenario("x", weight=-1.0), "x.weight"),
    (lambda: Scenario("x", road={"speed": 3.0}), "x.road.speed"),
    (lambda: Scenario("x", road={"road_class": "Q"}), "road_class"),
    (lambda: Scenario(""), "name"),
    (lambda: Envelope((Scenario("a"), Scenario("a"))), "distinct"),
    (lambda: Envelope((Scenario("a", weight=0.0),)), "weight"),
    (lambda: Envelope(()), "scenarios"),
    (lambda: Envelope.from_mapping({"scenarios": []}), "envelope"),
    (lambda: Envelope.from_mapping({"scenario": [{"params": {}}]}), "name"),
    (lambda: Envelope.from_file("envelope.yaml"), "path"),
    (lambda: optimize_envelope("series", [Scenario("a")], kind="best"), "kind"),
    (lambda: optimize_envelope("series", [Scenario("a")], maxiter=0), "maxiter"),
])
def test_bad_input_is_a_named_error(make, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        make()


def test_a_broken_file_is_a_named_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[[scenario]\nname = ", encoding="utf-8")
    with pytest.raises(isd.ParameterError, match="not valid TOML"):
        Envelope.from_file(bad)
    with pytest.raises(isd.ParameterError, match="cannot be read"):
        Envelope.from_file(tmp_path / "missing.json")
