"""Parameter sweeps: values, road axes, resumable disk store, Dask, section 5 of the paper."""

import os

import numpy as np
import pytest

import isd_control as isd
import isd_control.app.sweeps as sweep_mod


def test_sweep_values_equal_h2_rms_at_random_grid_points():
    e = np.linspace(0.0, 0.1, 21)
    p = np.linspace(0.005, 0.03, 17)
    res = isd.sweep("series", {"c": 1317.0}, e=e, p=p, chunk_size=50)
    assert res.dims == ("e", "p") and res.shape == (21, 17)
    rng = np.random.default_rng(0)
    for _ in range(20):
        i, j = rng.integers(21), rng.integers(17)
        ref = isd.h2_rms("series", {"c": 1317.0, "e": e[i], "p": p[j]}, method="control")
        for name in isd.OUTPUTS:
            assert res[name][i, j] == pytest.approx(getattr(ref, name), rel=1e-10)
        assert res["b"][i, j] == pytest.approx(isd.inertance(e[i], p[j]), rel=1e-14)


def test_road_axes():
    res = isd.sweep("passive", c=[600.0, 1200.0], v=[10.0, 30.0], road_class=["B", "D"])
    assert res.shape == (2, 2, 2)
    ref = isd.h2_rms("passive", {"c": 1200.0}, isd.RoadModel.iso8608("D", v=30.0))
    np.testing.assert_allclose([res[n][1, 1, 1] for n in isd.OUTPUTS], ref.as_array(), rtol=1e-14)
    # classes B -> D: 16 times the roughness Gq, so 4 times the RMS
    np.testing.assert_allclose(res["body_acceleration"][:, :, 1] / res["body_acceleration"][:, :, 0],
                               4.0, rtol=1e-12)


@pytest.mark.bitwise
def test_chunking_does_not_change_a_bit():
    kw = dict(e=np.linspace(0, 0.1, 13), p=np.linspace(0.005, 0.03, 11))
    a = isd.sweep("parallel", **kw, chunk_size=7)
    b = isd.sweep("parallel", **kw, chunk_size=10**6)
    for name in a.data:
        np.testing.assert_array_equal(a[name], b[name])


class Boom(RuntimeError):
    pass


@pytest.mark.bitwise
def test_interrupted_disk_sweep_resumes_without_recomputing(tmp_path, monkeypatch):
    kw = dict(e=np.linspace(0, 0.1, 10), p=np.linspace(0.005, 0.03, 9), chunk_size=8)
    expected = isd.sweep("series", {"c": 1317.0}, **kw)
    n_chunks = int(np.ceil(90 / 8))
    calls = []
    real = sweep_mod._evaluate_chunk

    def failing(spec, start, stop):
        calls.append(start)
        if len(calls) == 5:
            raise Boom("killed in chunk 5")
        return real(spec, start, stop)

    monkeypatch.setattr(sweep_mod, "_evaluate_chunk", failing)
    store = tmp_path / "sweep"
    with pytest.raises(Boom):
        isd.sweep("series", {"c": 1317.0}, store=store, **kw)
    done = sorted(f for f in os.listdir(store) if f.startswith("chunk_") and f.endswith(".npy"))
    assert len(done) == 4                                   # the four finished chunks
    assert not [f for f in os.listdir(store) if f.endswith(".claim")]   # the claim released
    assert not [f for f in os.listdir(store) if "tmp" in f]  # nothing half-written
    calls.clear()
    monkeypatch.setattr(sweep_mod, "_evaluate_chunk", real)
    counted = []
    monkeypatch.setattr(sweep_mod, "_evaluate_chunk",
                        lambda spec, a, b: counted.append(a) or real(spec, a, b))
    res = isd.sweep("series", {"c": 1317.0}, store=store, **kw)
    assert len(counted) == n_chunks - 4                      # only the missing chunks
    for name in expected.data:
        np.testing.assert_array_equal(res[name], expected[name])
    assert not [f for f in os.listdir(store) if "tmp" in f]
    # a different sweep refuses the same store
    with pytest.raises(isd.ParameterError, match="store"):
        isd.sweep("series", {"c": 1000.0}, store=store, **kw)


@pytest.mark.bitwise
@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_bits():
    distributed = pytest.importorskip("distributed")
    kw = dict(e=np.linspace(0, 0.1, 30), p=np.linspace(0.005, 0.03, 25), chunk_size=100)
    local = isd.sweep("series", {"c": 1317.0}, **kw)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        remote = isd.sweep("series", {"c": 1317.0}, client=client, **kw)
    for name in local.data:
        np.testing.assert_array_equal(remote[name], local[name])


@pytest.mark.parametrize("kwargs, name", [
    ({"q": [1.0]}, "q"), ({"e": [[0.1, 0.2]]}, "e"), ({"e": []}, "e"),
    ({"road_class": ["Z"]}, "road_class"), ({"p": [0.0, 0.01]}, "p"),
    ({"e": ["a"]}, "e"),
])
def test_bad_axes(kwargs, name):
    with pytest.raises((isd.ParameterError, isd.ParameterTypeError), match=f"'{name}'"):
        isd.sweep("series", **kwargs)




def test_a_store_backed_sweep_is_summarized_in_blocks_with_the_in_memory_answer(tmp_path):
    # issue 40: the command line's summary read every array whole (np.isfinite and a copy
    # of the finite values: 9 bytes a point) and --out built the whole file in memory. The
    # minimum is now taken in blocks of SUMMARY_BLOCK values from the store's memory-mapped
    # arrays: the same value and point as the in-memory sweep, in bounded memory
    import tracemalloc
    from isd_control.app import sweeps as sweeps_mod
    c = np.linspace(0.0, 3000.0, 2001)              # c = 0 at the start: inf there
    e = np.linspace(0.0, 0.1, 500)
    disk = isd.sweep("series", {"p": 0.015}, c=c, e=e, store=tmp_path / "s")
    mem = isd.sweep("series", {"p": 0.015}, c=c, e=e)
    assert isinstance(disk["body_acceleration"], np.memmap)
    for k in mem.data:
        # the minimum against numpy's over the whole in-memory array
        arr = np.asarray(mem[k])
        want = float(arr[np.isfinite(arr)].min())
        value, at = disk.minimum(k)
        assert value == want and at == mem.minimum(k)[1]
    tracemalloc.start()
    disk.minimum("dynamic_tire_load")
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    # a block read from the file (8 bytes a value), its mask (1) and the masked copy (8):
    # 17 bytes x SUMMARY_BLOCK and no more; the grid itself is only 8 MB a quantity, so the
    # bound is shown on a block of 4,096 values too (then ~70 kB, not the grid's 8 MB)
    assert peak < 20 * sweeps_mod.SUMMARY_BLOCK
    small = 1 << 12
    old, sweeps_mod.SUMMARY_BLOCK = sweeps_mod.SUMMARY_BLOCK, small
    try:
        tracemalloc.start()
        value, _ = disk.minimum("dynamic_tire_load")
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    finally:
        sweeps_mod.SUMMARY_BLOCK = old
    assert value == mem.minimum("dynamic_tire_load")[0] and peak < 64 * small
    # the file --out writes, streamed from the store, is the in-memory sweep's byte for byte,
    # and numpy reads it back
    import io
    a, b = io.BytesIO(), io.BytesIO()
    disk.write_npz(a)
    mem.write_npz(b)
    assert a.getvalue() == b.getvalue()
    with np.load(io.BytesIO(a.getvalue())) as z:
        np.testing.assert_array_equal(z["dynamic_tire_load"], mem["dynamic_tire_load"])
        np.testing.assert_array_equal(z["coord_c"], c)
