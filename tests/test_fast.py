"""The batched fast path against the python-control reference path."""

import numpy as np
import pytest

import isd_control as isd
from isd_control import Damper, Inerter, Spring, parallel, series

# A user-defined layout: spring k parallel [inerter b series (damper c parallel spring k2)]
USER = isd.QuarterCar(parallel(Spring(), series(Inerter(), parallel(Damper(), Spring("k2")))),
                      {"k2": 30000.0, "e": 0.03, "p": 0.01}, name="user", eccentric="b")


def _random_params(layout, n, rng):
    # the paper's bounds: e in [0, 0.1] m, c in (0, 4000] N s/m, p in [0.005, 0.03] m
    p = {"c": 4000.0 * (1.0 - rng.random(n))}
    if layout != "passive":
        p["e"] = rng.uniform(0.0, 0.1, n)
        p["p"] = rng.uniform(0.005, 0.03, n)
    return p


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["passive", "series", "parallel", USER])
def test_fast_equals_control_on_1000_random_designs(layout):
    rng = np.random.default_rng(2024)
    params = _random_params(layout, 1000, rng)
    fast = isd.h2_rms(layout, params, method="fast").as_array()
    ref = isd.h2_rms(layout, params, method="control").as_array()
    assert np.all(np.isfinite(ref))
    np.testing.assert_allclose(fast, ref, rtol=1e-9, atol=0)


@pytest.mark.bitwise
def test_fast_scalar_equals_fast_batch_bit_for_bit():
    # Python floats for one set, numpy arrays for a batch: the same operations, each
    # correctly rounded (+ - * / sqrt, frexp/ldexp for the frequency scale; no pow),
    # so equal bit for bit on every CPU whatever SIMD kernels numpy picks.
    for layout in ("series", "parallel", USER):
        params = _random_params(layout, 50, np.random.default_rng(5))
        batch = isd.h2_rms(layout, params).as_array()
        for i in range(50):
            one = isd.h2_rms(layout, {k: float(v[i]) for k, v in params.items()}).as_array()
            np.testing.assert_array_equal(one, batch[i])


@pytest.mark.bitwise
def test_chunked_batch_equals_unchunked(monkeypatch):
    params = _random_params("parallel", 3000, np.random.default_rng(9))
    whole = isd.h2_rms("parallel", params).as_array()
    import isd_control.numerics.pipeline as h2mod
    monkeypatch.setattr(h2mod, "CHUNK", 512)
    np.testing.assert_array_equal(isd.h2_rms("parallel", params).as_array(), whole)


def test_unbounded_entries_in_a_batch():
    c = np.array([0.0, 800.0, 0.0, 2500.0])
    for layout in ("passive", "series", "parallel", USER):
        r = isd.h2_rms(layout, {"c": c}).as_array()
        assert np.all(np.isposinf(r[[0, 2]])) and np.all(np.isfinite(r[[1, 3]]))
        ref = isd.h2_rms(layout, {"c": c}, method="control").as_array()
        np.testing.assert_allclose(r[[1, 3]], ref[[1, 3]], rtol=1e-9)
        assert np.all(np.isposinf(ref[[0, 2]]))


def test_degenerate_entries_lower_the_degree():
    # series layout with b = 0 at one entry: the leading coefficient vanishes there
    r = isd.h2_rms("series", {"b": np.array([0.0, 300.0]), "c": 1200.0}).as_array()
    assert np.all(np.isposinf(r[0]))
    np.testing.assert_allclose(r[1], isd.h2_rms("series", {"b": 300.0, "c": 1200.0},
                                                method="control").as_array(), rtol=1e-10)
    # parallel layout with b = 0 is exactly the passive car, also inside a batch
    r = isd.h2_rms("parallel", {"b": np.array([0.0, 50.0]), "c": 1500.0}).as_array()
    np.testing.assert_allclose(r[0], isd.h2_rms("passive", {"c": 1500.0}).as_array(), rtol=1e-12)


def test_random_networks_fast_equals_control():
    # any series-parallel strut: both paths, same values (or both unbounded)
    rng = np.random.default_rng(11)

    def random_net(depth):
        if depth == 0 or rng.random() < 0.35:
            kind = rng.integers(3)
            value = float(rng.uniform(0.2, 3.0))
            return [Spring(2e4 * value), Damper(1e3 * value), Inerter(2e2 * value)][kind]
        parts = [random_net(depth - 1) for _ in range(rng.integers(2, 4))]
        return (series if rng.random() < 0.5 else parallel)(*parts)

    checked = 0
    for _ in range(40):
        net = parallel(Spring(22000.0), random_net(3))     # keep a static spring path
        fast = isd.h2_rms(net, method="fast").as_array()
        ref = isd.h2_rms(net, method="control").as_array()
        assert np.array_equal(np.isinf(fast), np.isinf(ref)), net
        ok = np.isfinite(ref)
        np.testing.assert_allclose(fast[ok], ref[ok], rtol=1e-8, err_msg=str(net))
        checked += int(ok.all())
    assert checked > 20


def test_identical_lossless_branches_stay_finite_on_both_paths():
    # two identical undamped inerter-spring resonators in parallel: 2 Y, not a
    # repeated imaginary-axis factor that only numerical cancellation could remove
    resonator = series(Inerter(200.0), Spring(30000.0))
    net = parallel(Spring(), Damper(), resonator, resonator)
    Y = net.admittance({"k": 22000.0, "c": 1000.0})
    assert Y.den[0][0].size - 1 == 3                      # spring + one resonator pair
    fast = isd.h2_rms(net).as_array()
    ref = isd.h2_rms(net, method="control").as_array()
    assert np.all(np.isfinite(fast))
    np.testing.assert_allclose(fast, ref, rtol=1e-9)
    # and equal to one resonator of twice the inertance and stiffness
    twice = parallel(Spring(), Damper(), series(Inerter(400.0), Spring(60000.0)))
    np.testing.assert_allclose(isd.h2_rms(twice).as_array(), fast, rtol=1e-12)


def test_the_lean_scalar_route_equals_the_general_route():
    # a single design runs on the car's compiled evaluator; the same design as a one-element
    # batch runs the general array route: the same model, so equal to rounding
    rng = np.random.default_rng(8)
    for car in (isd.get_layout("passive"), isd.get_layout("series"), isd.get_layout("parallel"),
                USER):
        v0 = car.resolve()
        for _ in range(40):
            p = {k: float(v0[k] * 10.0 ** rng.uniform(-1, 1)) for k in ("ms", "mu", "kt", "c")}
            one = isd.h2_rms(car, p).as_array()
            batch = isd.h2_rms(car, {k: np.array([v]) for k, v in p.items()}).as_array()[0]
            np.testing.assert_allclose(one, batch, rtol=1e-12)


@pytest.mark.parametrize("case", ["zero element", "white velocity road", "nearly marginal"])
def test_the_lean_route_hands_over_where_it_does_not_apply(case):
    car = isd.QuarterCar(parallel(Spring("k"), Damper("c"), series(Inerter("b"), Damper("c2"))),
                         {"b": 300.0, "c2": 800.0})
    if case == "zero element":       # structure changes: the branch vanishes
        got, ref = isd.h2_rms(car, {"c2": 0.0}), isd.h2_rms("passive")
    elif case == "white velocity road":
        road = isd.RoadModel(cutoff=0.0)
        got, ref = isd.h2_rms(car, road=road), isd.h2_rms(car, road=road, method="control")
    else:                            # a pivot at rounding level: decided on the exact route
        p = {"ms": 0.3912, "mu": 17890.0, "kt": 621.9, "k": 2582000.0, "b": 80.49, "c": 669500.0}
        got, ref = isd.h2_rms("series", p), isd.h2_rms("series", p, method="exact")
    np.testing.assert_allclose(got.as_array(), ref.as_array(), rtol=1e-9)


# --- the compiled batch evaluator ----------------------------------------------------------

def _general(car, params, road=None, weighting=None):
    """Variances on the general array route (polynomials + recursion), every value an array."""
    from isd_control.numerics.recursion import variances_checked
    v = car.resolve(params)
    n = max(np.size(x) for x in v.values())
    flat = {k: np.broadcast_to(x, (n,)) for k, x in v.items()}
    den, nums = car.polynomials(flat, road or isd.RoadModel(), weighting=weighting)
    return variances_checked(den, nums, defer=True)


@pytest.mark.bitwise
@pytest.mark.parametrize("weighting", [None, "Wk"])
@pytest.mark.parametrize("name", ["passive", "series", "parallel", "user"])
def test_the_compiled_batch_equals_the_general_route_bit_for_bit(name, weighting):
    # the same operations in the same order, written into reused rows: equal, not close
    from isd_control.numerics.pipeline import compiled_chunk as _compiled_chunk
    car = USER if name == "user" else isd.get_layout(name)
    rng = np.random.default_rng(31)
    v0 = car.resolve()
    n = 2000
    params = {k: v0[k] * 10.0 ** rng.uniform(-1, 1, n) for k in ("ms", "kt")}
    params["c"] = v0["c"] * 10.0 ** rng.uniform(-3, 1, n)     # down to nearly undamped
    road = isd.RoadModel(v=15.0)
    v = car.resolve(params)
    fixed = {k: x for k, x in v.items() if np.ndim(x) == 0}
    varying = {k: x for k, x in v.items() if np.ndim(x)}
    out, near, check = _compiled_chunk(car, fixed, varying, road, weighting)
    ref, ref_near, ref_check = _general(car, params, road, weighting)
    for a, b in zip(out, ref):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(near, np.broadcast_to(ref_near, (n,)))
    np.testing.assert_array_equal(check, ref_check)
    assert check.sum() > 0                           # the rounding check is exercised


@pytest.mark.bitwise
def test_the_compiled_rounding_check_decides_as_the_general_one():
    from isd_control.numerics.pipeline import compiled_chunk as _compiled_chunk, recheck_compiled as _recheck_compiled
    from isd_control.numerics.recursion import moved as _moved
    car = isd.get_layout("series")
    rng = np.random.default_rng(4)
    n = 4000
    # nearly undamped designs (c of a few N s/m) cancel Routh pivots: the check's cases
    params = {"c": 10.0 ** rng.uniform(-1, 1.5, n), "e": rng.uniform(0, 0.1, n),
              "p": rng.uniform(0.005, 0.03, n)}
    v = car.resolve(params)
    road = isd.RoadModel()
    fixed = {k: x for k, x in v.items() if np.ndim(x) == 0}
    varying = {k: x for k, x in v.items() if np.ndim(x)}
    out, near, check = _compiled_chunk(car, fixed, varying, road, None)
    idx = np.flatnonzero(check)
    assert idx.size > 100
    got = _recheck_compiled(car, fixed, varying, idx, out, road, None)
    flat = {k: np.broadcast_to(x, (n,))[idx] for k, x in v.items()}
    den, nums = car.polynomials(flat, road)
    ref = _moved(den, nums, [o[idx] for o in out])
    np.testing.assert_array_equal(got, ref)
    assert 0 < got.sum() < idx.size                  # both outcomes occur


@pytest.mark.parametrize("case", ["zero entry", "marginal entry", "undamped structure",
                                  "white velocity road", "numpy scalars"])
def test_the_compiled_batch_hands_over_where_it_does_not_apply(case):
    car, road = isd.get_layout("series"), isd.RoadModel()
    c = np.array([800.0, 1200.0, 1600.0])
    if case == "zero entry":
        params = {"c": np.array([800.0, 0.0, 1600.0])}
    elif case == "marginal entry":           # a pivot of 1e-16 of its scale (test_accuracy)
        p = {"ms": 0.3912, "mu": 17890.0, "kt": 621.9, "k": 2582000.0, "b": 80.49, "c": 669500.0}
        params = {k: np.array([x, x]) for k, x in p.items()}
        params["c"] = np.array([669500.0, 1000.0])
    elif case == "undamped structure":
        car = isd.QuarterCar(parallel(Spring(), Inerter()), {"b": 100.0}, name="k||b")
        params = {"b": np.array([50.0, 100.0])}
    elif case == "white velocity road":
        road, params = isd.RoadModel(cutoff=0.0), {"c": c}
    else:
        params = {"c": c, "k": np.float64(22000.0)}
    n = len(next(iter(params.values())))
    ref = np.array([isd.h2_rms(car, {k: float(np.broadcast_to(x, (n,))[i])
                                     for k, x in params.items()}, road=road,
                               method="exact").as_array() for i in range(n)])
    # a few designs go one by one; repeated past pipeline.SMALL they go as one chunk
    for reps in (1, 20):
        tiled = {k: np.tile(x, reps) if np.ndim(x) else x for k, x in params.items()}
        got = isd.h2_rms(car, tiled, road=road).as_array()
        want = np.tile(ref, (reps, 1))
        assert np.array_equal(np.isinf(got), np.isinf(want))
        fin = np.isfinite(want)
        np.testing.assert_allclose(got[fin], want[fin], rtol=1e-9)


@pytest.mark.bitwise
def test_threads_never_share_the_workspace():
    # each thread has its own rows: concurrent batches give what they give alone
    from concurrent.futures import ThreadPoolExecutor
    rng = np.random.default_rng(12)
    batches = [_random_params("series", 3000 + 500 * i, rng) for i in range(6)]
    alone = [isd.h2_rms("series", p).as_array() for p in batches]
    with ThreadPoolExecutor(max_workers=3) as pool:
        for _ in range(3):
            together = list(pool.map(lambda p: isd.h2_rms("series", p).as_array(), batches))
            for a, b in zip(together, alone):
                np.testing.assert_array_equal(a, b)


@pytest.mark.bitwise
def test_the_prepared_one_design_route_gives_what_the_general_route_gives():
    # a dict of plain floats takes the prepared route (checks and model in one compiled call);
    # a read-only mapping of the same values takes the general one: equal values, equal errors
    from types import MappingProxyType
    rng = np.random.default_rng(21)
    nan = float("nan")
    cases = [None, {}, {"c": 0.0}, {"b": 0.0}, {"e": 0.0, "p": 0.01}, {"c": 1e-120},
             {"c": -5.0}, {"c": nan}, {"c": 1200}, {"p": 0.0}, {"e": 0.05, "b": 300.0},
             {"m": 2.0, "r": 0.05}, {"x": 1.0}, {"ms": 1e200}, {"kt": float("inf")},
             {"p": 0.02, "c": 900.0, "e": 0.03}, {"e": 0.03, "c": 900.0, "p": 0.02}]
    cases += [{"c": float(c), "e": float(e), "p": float(p), "k": float(k)}
              for c, e, p, k in zip(10 ** rng.uniform(0, 4, 30), rng.uniform(0, 0.1, 30),
                                    rng.uniform(0.005, 0.03, 30), 10 ** rng.uniform(3, 6, 30))]
    for layout in ("passive", "series", "parallel", USER):
        car = isd.as_car(layout)
        for weighting in (None, "Wk"):
            for p in cases:
                if p is not None:
                    p = {k: v for k, v in p.items() if k in car.parameter_names or k == "x"}
                got = []
                for mapping in (p, None if p is None else MappingProxyType(dict(p))):
                    try:
                        got.append(isd.h2_rms(car, mapping, weighting=weighting).as_array())
                    except (isd.ParameterError, isd.ParameterTypeError) as err:
                        got.append(f"{type(err).__name__}: {err}")
                if isinstance(got[0], str):
                    assert got[0] == got[1], (layout, p)
                else:
                    np.testing.assert_array_equal(got[0], got[1])


@pytest.mark.bitwise
def test_the_stacked_rounding_check_in_blocks_decides_as_in_one(monkeypatch):
    # reruns longer than a chunk go in blocks (bounded workspace): the same decisions
    from isd_control.numerics import pipeline
    params = {"c": 10.0 ** np.random.default_rng(6).uniform(-1, 1.5, 3000)}
    whole = isd.h2_rms("series", params).as_array()
    monkeypatch.setattr(pipeline, "CHUNK", 256)        # blocks of 64 designs
    np.testing.assert_array_equal(isd.h2_rms("series", params).as_array(), whole)
