"""Threads over a batch's chunks: the same bits for any number, really side by side, the
number checked and scoped."""

import os
import threading

import numpy as np
import pytest

import isd_control as isd
from isd_control.numerics.delayed import delayed_h2
from isd_control.errors import ParameterError, ParameterTypeError
from isd_control.numerics.delayed import EIG_CHUNK
from isd_control.numerics.workers import get_workers, map_chunks, resolve_workers, set_workers


def _batch(n, seed=0):
    rng = np.random.default_rng(seed)
    return {"front_c": rng.uniform(500.0, 3000.0, n), "rear_c": rng.uniform(500.0, 3000.0, n)}


@pytest.mark.parametrize("car", [isd.HalfCar("series", "series"), isd.FullCar("series", "parallel")],
                         ids=["half", "full"])
def test_any_number_of_workers_gives_the_same_bits_and_the_right_rows(car):
    # three full chunks and a short one: every worker count splits them differently; two
    # designs whose series damper is 0 N s/m (the strut loses its state) in two chunks go to
    # the exact route alone
    batch = _batch(3 * EIG_CHUNK + 5)
    batch["front_c"][[5, 2 * EIG_CHUNK + 3]] = 0.0
    one = isd.h2_rms(car, batch, workers=1).as_array()
    for workers in (2, 3, 8):
        assert np.array_equal(isd.h2_rms(car, batch, workers=workers).as_array(), one)
    with set_workers(2):
        assert np.array_equal(isd.h2_rms(car, batch).as_array(), one)
    # each row belongs to its own design: designs of the last chunks against the exact route
    # one by one (1e-10: the eigenbasis route's guarantee, EIG_COND_MAX)
    for i in (0, 5, EIG_CHUNK + 1, 2 * EIG_CHUNK + 3, 3 * EIG_CHUNK + 4):
        alone = isd.h2_rms(car, {k: float(v[i]) for k, v in batch.items()}).as_array()
        np.testing.assert_allclose(one[i], alone, rtol=1e-10)


def test_chunks_run_side_by_side_on_distinct_threads():
    # both jobs must be in flight at once to pass the barrier (one thread would time out)
    barrier = threading.Barrier(2, timeout=30)
    seen = []

    def job(start):
        barrier.wait()
        seen.append(threading.get_ident())
        return start * 10

    assert map_chunks(job, [0, 1], 2) == [0, 10]
    assert len(set(seen)) == 2


def test_map_chunks_keeps_order_and_raises_a_chunks_error():
    assert map_chunks(lambda s: -s, range(7), 3) == [0, -1, -2, -3, -4, -5, -6]
    assert map_chunks(lambda s: -s, [], 3) == []

    def bad(start):
        if start == 2:
            raise ZeroDivisionError("chunk 2")
        return start

    with pytest.raises(ZeroDivisionError, match="chunk 2"):
        map_chunks(bad, range(4), 2)


def test_the_default_is_the_cpus_this_process_may_use():
    if not hasattr(os, "sched_getaffinity"):
        pytest.skip("the system does not tell a process's CPUs")
    assert get_workers() == len(os.sched_getaffinity(0))


def test_set_workers_is_scoped_to_its_block_and_its_thread():
    default = get_workers()
    with set_workers(3):
        assert get_workers() == 3
        with set_workers(1):
            assert get_workers() == 1
        assert get_workers() == 3
    assert get_workers() == default
    with pytest.raises(RuntimeError):
        with set_workers(5):
            raise RuntimeError("inside")
    assert get_workers() == default
    # a block open in another thread does not reach this one
    inside, leave, seen = threading.Event(), threading.Event(), []

    def other():
        with set_workers(7):
            seen.append(get_workers())
            inside.set()
            leave.wait(30)

    t = threading.Thread(target=other)
    t.start()
    assert inside.wait(30)
    try:
        assert get_workers() == default
    finally:
        leave.set()
        t.join(30)
    assert seen == [7]


@pytest.mark.parametrize("value, error", [(0, ParameterError), (-1, ParameterError),
                                          (1.5, ParameterTypeError), (True, ParameterTypeError),
                                          ("2", ParameterTypeError)])
@pytest.mark.parametrize("call", ["h2_rms half", "h2_rms quarter", "delayed_h2", "set_workers",
                                  "resolve_workers"])
def test_a_bad_number_of_workers_is_a_named_error(call, value, error):
    calls = {
        "h2_rms half": lambda: isd.h2_rms(isd.HalfCar("series", "series"), workers=value),
        "h2_rms quarter": lambda: isd.h2_rms("series", workers=value),
        "delayed_h2": lambda: delayed_h2(isd.HalfCar("passive", "passive"), workers=value),
        "set_workers": lambda: set_workers(value).__enter__(),
        "resolve_workers": lambda: resolve_workers(value),
    }
    with pytest.raises(error, match=r"parameter 'workers' = .*: must be an integer >= 1"):
        calls[call]()
    assert issubclass(error, (ValueError, TypeError))


def test_a_task_on_a_cluster_runs_its_batches_in_its_own_thread(monkeypatch):
    # the atlas's task and the sweep's Dask chunk each run in one thread (the cluster's
    # threads are its workers): seen from inside, get_workers() is 1, and back outside the
    # default again
    from isd_control.app import sweeps
    from isd_control.optimization import atlas
    seen = []
    monkeypatch.setattr(atlas, "_optimize_structure", lambda *a: seen.append(get_workers()))
    monkeypatch.setattr(sweeps, "_evaluate_chunk", lambda *a: seen.append(get_workers()))
    default = get_workers()
    with set_workers(4):
        atlas._task(None, None)
        sweeps._evaluate_chunk_in_one_thread(None, 0, 1)
        assert get_workers() == 4
    assert seen == [1, 1] and get_workers() == default
