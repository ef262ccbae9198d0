"""The structure atlas: both routes agree, every optimum checked, reductions, groups, report."""

import hashlib
import json
import os

import numpy as np
import pytest

import isd_control as isd
from isd_control.optimization.atlas import structure_car
from isd_control import UnifiedObjective
from isd_control.optimization.atlas import SAME_J, optimize_structure
from isd_control.cli import main
from isd_control.networks.structures import Structure


@pytest.fixture(scope="module")
def atlas3():
    return isd.atlas(3)


@pytest.mark.slow
def test_paper_layouts_agree_with_the_paper_optimizer(atlas3):
    paper = atlas3.paper_layouts
    series = isd.certify(UnifiedObjective("series"))          # the paper-layout route, (e, c, p)
    assert paper["series"].feasible and series.feasible
    # two searches (DE + certificate over (b, c); certificate over (e, c, p)) reach one optimum:
    # agreement to the certificate's polish, far below any difference that could matter
    assert paper["series"].objective == pytest.approx(series.objective, rel=1e-9)
    assert not paper["parallel"].feasible and not isd.certify(UnifiedObjective("parallel")).feasible
    assert paper["passive"].feasible and paper["passive"].objective == pytest.approx(3.0, abs=1e-7)
    for row in isd.atlas_summary(atlas3)["agreement"]:
        assert abs(row["difference"]) <= 1e-9 * row["paper_route_J"]


@pytest.mark.slow
def test_every_optimum_is_reevaluated(atlas3):
    # independent routes (issue 27: the old test re-checked control_error <= CONTROL_TOL, true by
    # the code, and re-ran the package's own Goal): the reported RMS values against the 60-digit
    # route at the reported parameters, and J against the paper's eq. (11) written out here
    passive = isd.h2_rms("passive", method="exact").as_array()
    for e in atlas3.entries:
        if np.isfinite(e.objective):
            assert e.reference in ("control", "exact")
            rms = np.array(list(e.rms.values()))
            exact = isd.h2_rms(structure_car(e.structure), e.params, method="exact").as_array()
            np.testing.assert_allclose(rms, exact, rtol=1e-9)         # the float routes' bound
            ratios = rms / passive
            # eq. (11): the sum of the three ratios, plus the punishment 100 where any ratio
            # exceeds 1 (beyond float64's decision, 1e-9)
            punished = bool(np.any(ratios > 1 + 1e-9))
            assert e.feasible == (not punished), e.name
            assert e.objective == pytest.approx(ratios.sum() + 100.0 * punished, rel=1e-9)
        else:
            assert "lossless" in e.reduction and "c" not in e.structure.kinds.values()


@pytest.mark.slow
def test_certificate_certifies_feasible_optima(atlas3):
    for e in atlas3.entries:
        if e.feasible:
            # the multi-start search is never beaten by the global one beyond its polish, which
            # keeps the constrained ratios <= 1, FEASIBILITY_TOL (1e-9) inside the bound the
            # global search may use: a few 1e-9 of J (measured 3.4e-9 on k ∥ (b — c — k1))
            assert e.gap >= -1e-8 * e.objective, e.name


@pytest.mark.slow
def test_exact_reductions_equal_the_smaller_structure(atlas3):
    found = 0
    for e in atlas3.entries:
        if e.reduces_to and "(open, exact)" in e.reduction and e.reduction.count("=") == 1:
            small = atlas3[e.reduces_to]
            # the larger structure contains the smaller as a limit within its bounds, and its
            # optimum sits there: both optima are one J, to the certificates' precision
            assert e.objective == pytest.approx(small.objective, rel=1e-8), e.name
            found += 1
    assert found >= 2


@pytest.mark.slow
def test_groups_share_one_optimum(atlas3):
    groups = {}
    for e in atlas3.entries:
        groups.setdefault(e.group, []).append(e)
    # a group is one optimum realized by different networks: each member's car has the
    # leader's closed-loop gains (an independent route: the car's own frequency response, not
    # the grouping rule's J, RMS and strut admittance; 0.1-100 Hz, wider than its 0.5-50 Hz)
    f = np.geomspace(0.1, 100.0, 60)
    assert any(len(m) > 1 for m in groups.values())              # (not vacuous)
    for members in groups.values():
        if len(members) > 1:
            leader = atlas3[members[0].group_leader]
            assert leader.n_elements == min(m.n_elements for m in members)
            ref = isd.frequency_response(structure_car(leader.structure), leader.params, f, hz=True)
            for m in members:
                got = isd.frequency_response(structure_car(m.structure), m.params, f, hz=True)
                for name in isd.OUTPUTS:
                    np.testing.assert_allclose(got.gain[name], ref.gain[name], rtol=1e-2,
                                               err_msg=f"{m.name} vs {leader.name}")
    # the series layout leads a group holding the structures that reduce to it
    assert atlas3["k ∥ (c1 — (c2 ∥ b))"].effective == "k ∥ (b — c)"


@pytest.mark.slow
def test_the_tuned_structure_beats_the_series_layout(atlas3):
    s = isd.atlas_summary(atlas3)
    best = s["distinct"][0]
    assert best["effective"] == "k ∥ (b — (c ∥ k1))"
    assert best["dJ"] < -0.1
    # an independent route: the same structure optimized by the GA from its own network
    net = isd.parallel(isd.Spring("k"), isd.series(isd.Inerter("b"),
                                                    isd.parallel(isd.Damper("c"), isd.Spring("k1"))))
    lo, hi = UnifiedObjective("series").b_range
    res = isd.optimize(net, variables={"b": (lo, hi), "c": (0, 4000), "k1": (1e3, 1e6)},
                       seed=3, stall_generations=60, certify_result=False)
    assert res.objective >= atlas3["k ∥ (b — (c ∥ k1))"].objective - 1e-9
    assert res.objective - atlas3["k ∥ (b — (c ∥ k1))"].objective < 1e-3


def test_a_lossless_structure_is_unbounded():
    e = optimize_structure(Structure.from_tree("b"))
    assert np.isposinf(e.objective) and not e.feasible and "lossless" in e.reduction


def test_constrained_objective_in_the_atlas():
    s = Structure.from_tree(("S", ("b", "c")))
    e = optimize_structure(s, objective="body_acceleration")
    lo, hi = UnifiedObjective("series").b_range
    ref = isd.optimize("series", variables={"b": (lo, hi), "c": (0.0, 4000.0)},
                       objective="body_acceleration", algorithm="de", seed=0)
    assert e.feasible and e.objective == pytest.approx(ref.certificate.objective, rel=1e-9)
    assert e.ratios["suspension_working_space"] <= 1 + 1e-9
    assert e.ratios["dynamic_tire_load"] <= 1 + 1e-9


@pytest.mark.bitwise
@pytest.mark.slow
def test_dask_gives_the_same_atlas_to_the_last_bit():
    distributed = pytest.importorskip("distributed")
    local = isd.atlas(2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        remote = isd.atlas(2, client=client)
    assert [e.name for e in local.entries] == [e.name for e in remote.entries]
    for a, b in zip(local.entries, remote.entries):
        assert a.params == b.params and a.rms == b.rms and a.objective == b.objective
    assert remote.settings["workers"] == 2


@pytest.mark.parametrize("kwargs, match", [
    ({"max_elements": 0}, "max_elements"),
    ({"objective": "comfort"}, "objective"),
    ({"bounds": {"x": (0, 1)}}, "bounds"),
    ({"bounds": {"b": (1, 2), "e": (0, 0.1)}}, "bounds"),
    ({"bounds": [(0, 1)]}, "bounds"),
    ({"seed": -1}, "seed"),
    ({"vehicle": "series"}, "vehicle"),
    ({"vehicle": isd.HalfCar("passive", "passive"), "axles": "middle"}, "axles"),
    ({"vehicle": isd.HalfCar("passive", "passive"), "weighting": "Wk"}, "weighting"),
    ({"vehicle": isd.HalfCar("passive", "passive"), "objective": "body_acceleration"}, "objective"),
    ({"vehicle": isd.FullCar("passive", "passive"), "params": {"xx": 1.0}}, "xx"),
])
def test_atlas_bad_input(kwargs, match):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=match):
        isd.atlas(**{"max_elements": 1, **kwargs})


def test_report_folder_is_complete_and_checksummed(tmp_path):
    a = isd.atlas(2)
    out = tmp_path / "atlas"
    path = isd.write_atlas_report(a, out)
    text = open(path, encoding="utf-8").read()
    assert "Both routes agree" in text and "k ∥ (b — c)" in text
    manifest = json.loads((out / "manifest.json").read_text())
    for name, digest in manifest["files"].items():
        assert hashlib.sha256((out / name).read_bytes()).hexdigest() == digest
    for name in ("atlas.csv", "atlas.json", "ranking.png", "networks.png", "agreement.csv"):
        assert name in manifest["files"]
    rows = json.loads((out / "atlas.json").read_text())
    assert [r["name"] for r in rows] == [e.name for e in a.entries]
    # a file the user added to the report is never deleted: the report is refused...
    (out / "stray.txt").write_text("mine")
    with pytest.raises(isd.ParameterError, match="'out'.*stray.txt"):
        isd.write_atlas_report(a, out)
    assert (out / "stray.txt").read_text() == "mine"
    # ...and replaced whole once it is moved away
    os.remove(out / "stray.txt")
    (out / "atlas.csv").unlink()                            # a deleted report file loses nothing
    isd.write_atlas_report(a, out)
    assert (out / "atlas.csv").exists()
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".atlas.")]


def test_cli_atlas(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["atlas", "--max-elements", "2", "--out", str(out), "--json",
                 "--no-progress"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["report"].endswith("report.md") and len(data["structures"]) == 6
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    assert main(["atlas", "--max-elements", "1", "--out", str(other)]) == 2
    assert "holds other files" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:         # argparse: a usage error, no traceback
        main(["atlas", "--max-elements", "1", "--out", str(out), "--objective", "x"])
    assert exc.value.code == 2 and "objective" in capsys.readouterr().err
    # the vehicles' atlas: its named errors before any work
    assert main(["atlas", "--max-elements", "1", "--out", str(tmp_path / "v"), "--vehicle",
                 "half", "--weighting", "Wk"]) == 2
    assert "--weighting" in capsys.readouterr().err
    assert main(["atlas", "--max-elements", "1", "--out", str(tmp_path / "w"), "--vehicle",
                 "full", "--objective", "body_acceleration"]) == 2
    assert "heave_acceleration" in capsys.readouterr().err and not (tmp_path / "w").exists()


def test_atlas_plot_and_schematics():
    import matplotlib
    matplotlib.use("Agg")
    a = isd.atlas(2)
    fig, axes = isd.atlas_plot(a)
    labels = [t.get_text() for t in axes[0].get_yticklabels()]
    assert any("[series]" in t for t in labels) and any("[parallel]" in t for t in labels)
    # the schematic's extent follows the network: parallel widths add, series heights add
    lay = isd.network_layout(isd.get_layout("parallel").strut)
    assert (lay.width, lay.height) == (3.0, 1.4)
    lay = isd.network_layout(Structure.from_tree(("S", ("b", ("P", ("c", "k"))))).strut)
    assert lay.width == 3.0 and lay.height == pytest.approx(2.8)
    assert sorted(t for *_, t in lay.labels) == ["b", "c", "k", "k1"]
    with pytest.raises(isd.ParameterTypeError, match="network"):
        isd.network_layout("k ∥ c")


def test_the_report_compares_the_positive_real_bound_with_the_atlas(tmp_path):
    import csv
    from isd_control.app.atlas_report import atlas_report
    # without an inertance at infinity, the degree-1 bound is the series layout: the report's
    # row must find the atlas's k ∥ (b — c) at the same J (two independent routes)
    result, path = atlas_report(tmp_path / "atlas", 2, bound_degrees=(1,),
                                bound_search={"b_max": 0.0, "maxiter": 60, "starts": 4})
    text = open(path, encoding="utf-8").read()
    assert "## The positive-real bound" in text and "![bound](bound.png)" in text
    rows = list(csv.DictReader(open(tmp_path / "atlas" / "bound.csv", encoding="utf-8")))
    assert rows[0]["structure"] == "k ∥ (b — c)"
    assert abs(float(rows[0]["gap_percent"])) < 1e-5
    assert float(rows[0]["structure_J"]) == pytest.approx(result["k ∥ (b — c)"].objective, rel=1e-12)
    assert (tmp_path / "atlas" / "bound.png").stat().st_size > 10_000
    with pytest.raises(isd.ParameterError, match="bound_degrees"):
        atlas_report(tmp_path / "other", 1, bound_degrees=(1,), limits={"c.force": 800.0})


# -- the atlas on a vehicle -------------------------------------------------------------------

@pytest.mark.parametrize("vehicle, axles", [
    (isd.FullCar("passive", "passive"), "rear"),
    (isd.HalfCar("passive", "series"), "both"),
])
def test_a_structure_on_a_vehicles_struts(vehicle, axles):
    # the series structure k ∥ (b — c) on the vehicle's struts: its optimum's RMS values are
    # those of the vehicle built from the registered series layout with the same b and c
    # (another construction of the same car), its ratios those against the vehicle's passive
    # counterpart, and its J eq. (11) over the vehicle's goal outputs
    e = optimize_structure(Structure.from_tree(("S", ("b", "c"))), vehicle=vehicle, axles=axles,
                           pop_size=12, stall_generations=4)
    sides = ("front", "rear") if axles == "both" else (axles,)
    layouts = {side: "series" if side in sides else getattr(vehicle, side).name
               for side in ("front", "rear")}
    car = type(vehicle)(layouts["front"], layouts["rear"])
    prefix = "" if axles == "both" else f"{axles}_"
    ref = isd.h2_rms(car, {f"{prefix}{k}": v for k, v in e.params.items()})
    assert sorted(e.params) == ["b", "c"]
    for k, v in ref.as_dict().items():
        assert e.rms[k] == pytest.approx(v, rel=1e-12), k
    passive_car, passive_params = vehicle.passive_counterpart({})
    passive = isd.h2_rms(passive_car, passive_params)
    ratios = [getattr(ref, k) / getattr(passive, k) for k in vehicle.goal_outputs]
    assert list(e.ratios) == list(vehicle.goal_outputs)
    np.testing.assert_allclose(list(e.ratios.values()), ratios, rtol=1e-12)
    from isd_control.paper_data import PUNISHMENT
    want = sum(ratios) + (0.0 if max(ratios) <= 1 + 1e-9 else PUNISHMENT)
    assert e.objective == pytest.approx(want, rel=1e-9)
    assert e.control_error < 1e-8 and e.reference == "control"


@pytest.mark.slow
def test_vehicle_atlas_and_its_report(tmp_path):
    result, path = isd.atlas_report(str(tmp_path / "a"), 1, vehicle=isd.HalfCar("passive", "passive"),
                                    axles="rear")
    assert result.settings["vehicle"] == "half car (passive / passive)" and result.paper_route == {}
    assert set(result.passive) == set(isd.HALF_CAR_OUTPUTS)
    text = open(path).read()
    assert "on the rear strut of the half car" in text and "ratio_pitch_acceleration" in text
    with pytest.raises(isd.ParameterError, match="bound_degrees"):
        isd.atlas_report(str(tmp_path / "b"), 1, vehicle=isd.HalfCar("passive", "passive"),
                         bound_degrees=(1,))


def test_a_tie_at_the_certificates_accuracy_beats_nothing(atlas3):
    # issue 38: the atlas report said "12 structure(s) beat the series layout ... 7
    # distinct", two of them ties at dJ = -3e-13 and the series layout listed as beating
    # itself (a structure reducing to it). A tie within SAME_J is no improvement.
    import dataclasses
    series = atlas3.paper_layouts["series"]
    better = {e.name for e in atlas3.better_than(series.name)}
    assert series.name not in better
    for name in better:
        e = atlas3[name]
        assert e.objective < series.objective * (1 - SAME_J)
        assert e.effective != series.name
    # a made-up entry 3e-13 below the series optimum is a tie; 1e-4 below, an improvement
    other = next(e for e in atlas3.entries if e.name not in better and e.name != series.name
                 and e.feasible)
    for dJ, counted in ((-3e-13, False), (-1e-4, True)):
        fake = dataclasses.replace(other, objective=series.objective + dJ, reduces_to="",
                                   group_leader="")
        made = dataclasses.replace(atlas3, entries=tuple(
            fake if e.name == other.name else e for e in atlas3.entries))
        assert (other.name in {e.name for e in made.better_than(series.name)}) is counted
    # and the report's count is the distinct improvements'
    summ = isd.atlas_summary(atlas3)
    assert len(summ["beats_series"]) == len(better)
