"""Fault injection for sweep stores: every case ends in the exact uninterrupted result or a clear
error, never in wrong data."""

import glob
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import isd_control as isd
import isd_control.app.store as store_mod
from isd_control.app.store import StoreWarning

E = np.linspace(0.0, 0.1, 40)
P = np.linspace(0.005, 0.03, 30)
CHUNK = 40                       # 30 chunks: enough to interleave writers


def reference(c=1317.0):
    """The sweep computed in memory, no store: what every store run must return exactly."""
    return isd.sweep("series", {"c": c}, e=E, p=P, chunk_size=CHUNK)


def stored(path, c=1317.0):
    return isd.sweep("series", {"c": c}, e=E, p=P, chunk_size=CHUNK, store=str(path))


def assert_exact(res, ref):
    for name in ref.data:
        np.testing.assert_array_equal(np.asarray(res[name]), ref[name])


# a writer in its own process: starts at an agreed instant, counts the chunks it computes
WRITER = r"""
import json, sys, time
import numpy as np
import isd_control as isd
import isd_control.app.store as S
path, start, c, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
count = [0]
orig = S.ChunkStore.save
def save(self, i, a):
    count[0] += 1
    time.sleep(0.01)                  # a slower writer, so that the two interleave
    orig(self, i, a)
S.ChunkStore.save = save
while time.time() < start:
    pass
try:
    res = isd.sweep("series", {"c": c}, e=np.linspace(0.0, 0.1, 40),
                    p=np.linspace(0.005, 0.03, 30), chunk_size=40, store=path)
    np.save(out, np.asarray(res["body_acceleration"]))
    print(json.dumps({"ok": True, "computed": count[0]}))
except isd.ParameterError as err:
    print(json.dumps({"ok": False, "error": str(err), "computed": count[0]}))
"""


def _writers(path, cs, tmp_path):
    start = time.time() + 3.0           # every interpreter is up by then
    procs = [subprocess.Popen([sys.executable, "-c", WRITER, str(path), str(start), str(c),
                               str(tmp_path / f"out{k}.npy")], stdout=subprocess.PIPE, text=True)
             for k, c in enumerate(cs)]
    outs = [json.loads(p.communicate(timeout=120)[0]) for p in procs]
    return outs


@pytest.mark.slow
def test_two_writers_of_different_sweeps_one_is_refused(tmp_path):
    store = tmp_path / "store"
    outs = _writers(store, [1317.0, 2500.0], tmp_path)
    ok = [k for k, o in enumerate(outs) if o["ok"]]
    assert len(ok) == 1, outs                                   # exactly one wins the store
    loser = outs[1 - ok[0]]
    assert "different sweep" in loser["error"] and "'store'" in loser["error"]
    winner_c = [1317.0, 2500.0][ok[0]]
    np.testing.assert_array_equal(np.load(tmp_path / f"out{ok[0]}.npy"),
                                  reference(winner_c)["body_acceleration"])
    # the store is not poisoned: a later resume returns the winner's sweep exactly
    assert_exact(stored(store, winner_c), reference(winner_c))


@pytest.mark.slow
def test_two_writers_of_the_same_sweep_share_the_chunks(tmp_path):
    store = tmp_path / "store"
    outs = _writers(store, [1317.0, 1317.0], tmp_path)
    assert all(o["ok"] for o in outs), outs
    ref = reference()["body_acceleration"]
    for k in range(2):
        np.testing.assert_array_equal(np.load(tmp_path / f"out{k}.npy"), ref)
    # each of the 30 chunks computed once in all (claims), not once per writer
    assert sum(o["computed"] for o in outs) == 30, outs
    assert min(o["computed"] for o in outs) > 0, outs           # and they did interleave


def _damage(store, how):
    chunk = sorted(glob.glob(os.path.join(store, "chunk_*.npy")))[3]
    data = open(chunk, "rb").read()
    if how == "flip":
        i = len(data) - 100                                    # inside the float payload
        data = data[:i] + bytes([data[i] ^ 0xFF]) + data[i + 1:]
    elif how == "truncate":
        data = data[: len(data) // 2]
    with open(chunk, "wb") as f:
        f.write(data)
    for r in glob.glob(os.path.join(store, "result_*.npy")):
        os.remove(r)                                            # force a re-assembly
    return chunk


@pytest.mark.parametrize("how", ["flip", "truncate"])
def test_a_damaged_chunk_is_recomputed_with_a_warning(tmp_path, how):
    store = tmp_path / "store"
    ref = reference()
    stored(store)
    chunk = _damage(str(store), how)
    with pytest.warns(StoreWarning, match=os.path.basename(chunk)):
        res = stored(store)
    assert_exact(res, ref)
    assert not glob.glob(os.path.join(store, ".tmp*"))         # no temporary file left


def test_a_damaged_result_file_is_reassembled(tmp_path):
    store = tmp_path / "store"
    ref = reference()
    stored(store)
    path = os.path.join(store, "result_body_acceleration.npy")
    with open(path, "r+b") as f:
        f.seek(-8, 2)
        f.write(b"\x00" * 8)
    assert_exact(stored(store), ref)


def test_chunks_without_metadata_are_refused(tmp_path):
    store = tmp_path / "store"
    stored(store)
    os.remove(store / "sweep.json")
    with pytest.raises(isd.ParameterError, match="no metadata"):
        stored(store, c=2000.0)


def test_unreadable_or_other_format_metadata_is_refused(tmp_path):
    store = tmp_path / "store"
    stored(store)
    meta = json.loads((store / "sweep.json").read_text())
    meta["store_format"] = 1
    (store / "sweep.json").write_text(json.dumps(meta))
    with pytest.raises(isd.ParameterError, match="store format"):
        stored(store)
    (store / "sweep.json").write_text("{not json")
    with pytest.raises(isd.ParameterError, match="unreadable"):
        stored(store)


def test_a_store_of_another_package_version_is_not_resumed(tmp_path, monkeypatch):
    store = tmp_path / "store"
    stored(store)
    monkeypatch.setattr(store_mod, "__version__", "99.0")
    with pytest.raises(isd.ParameterError, match="different sweep"):
        stored(store)


@pytest.mark.parametrize("change", [
    {"road": isd.RoadModel(v=25.0)}, {"road": isd.RoadModel(gain="paper_eq10")},
    {"chunk_size": 41}, {"base": {"c": 1317.0, "k": 25000.0}},
])
def test_every_option_that_changes_values_changes_the_fingerprint(tmp_path, change):
    store = tmp_path / "store"
    stored(store)
    kwargs = {"chunk_size": CHUNK, **change}
    base = kwargs.pop("base", {"c": 1317.0})
    with pytest.raises(isd.ParameterError, match="different sweep"):
        isd.sweep("series", base, e=E, p=P, store=str(store), **kwargs)


def test_files_honour_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        stored(tmp_path / "store")
    finally:
        os.umask(old)
    modes = {os.path.basename(f): os.stat(f).st_mode & 0o777
             for f in glob.glob(os.path.join(tmp_path / "store", "*"))}
    assert modes and set(modes.values()) == {0o640}, modes


def test_a_store_path_that_is_a_file_is_refused(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(isd.ParameterError, match="'store'"):
        stored(f)


KILLED = r"""
import sys
import numpy as np
import isd_control as isd
isd.sweep("series", {"c": 1317.0}, e=np.linspace(0.0, 0.1, 400), p=np.linspace(0.005, 0.03, 300),
          chunk_size=100, store=sys.argv[1])
"""
KILLED_CHUNKS = 400 * 300 // 100           # ~2.5 s of work here: the kill lands well inside it


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_kill_at_a_random_point_then_resume(tmp_path, seed):
    store = tmp_path / "store"
    rng = np.random.default_rng(seed)
    proc = subprocess.Popen([sys.executable, "-c", KILLED, str(store)])
    # let it get into the chunks (interpreter start ~1 s), then kill -9 at a random moment
    deadline = time.time() + 60
    while not glob.glob(os.path.join(store, "chunk_*.npy")) and time.time() < deadline:
        time.sleep(0.01)
    time.sleep(rng.uniform(0.0, 0.5))
    proc.send_signal(signal.SIGKILL)
    # it was killed mid-sweep, else the test proves nothing (issue 27: it passed when the child
    # finished first): the signal's status, and fewer chunks than the sweep has, no results
    assert proc.wait() == -signal.SIGKILL
    assert len(glob.glob(os.path.join(store, "chunk_*.npy"))) < KILLED_CHUNKS
    assert not os.path.exists(os.path.join(store, "results.json"))
    e, p = np.linspace(0.0, 0.1, 400), np.linspace(0.005, 0.03, 300)
    res = isd.sweep("series", {"c": 1317.0}, e=e, p=p, chunk_size=100, store=str(store))
    ref = isd.sweep("series", {"c": 1317.0}, e=e, p=p, chunk_size=100)
    assert_exact(res, ref)
    assert not glob.glob(os.path.join(store, ".tmp*"))
    assert not glob.glob(os.path.join(store, "*.claim"))


READER = r"""
import sys
import numpy as np
import isd_control as isd
res = isd.sweep("series", {"c": 1317.0}, e=np.linspace(0.0, 0.1, 40),
                p=np.linspace(0.005, 0.03, 30), chunk_size=40, store=sys.argv[1])
np.save(sys.argv[2], np.asarray(res["dynamic_tire_load"]))
"""


@pytest.mark.slow
def test_three_readers_of_a_finished_store_at_once(tmp_path):
    store = tmp_path / "store"
    stored(store)
    before = {f: os.stat(f).st_mtime_ns for f in glob.glob(os.path.join(store, "result_*.npy"))}
    procs = [subprocess.Popen([sys.executable, "-c", READER, str(store), str(tmp_path / f"r{k}.npy")])
             for k in range(3)]
    assert [p.wait(timeout=120) for p in procs] == [0, 0, 0]
    ref = reference()["dynamic_tire_load"]
    for k in range(3):
        np.testing.assert_array_equal(np.load(tmp_path / f"r{k}.npy"), ref)
    # readers of a complete store only read: the results were not rewritten
    after = {f: os.stat(f).st_mtime_ns for f in glob.glob(os.path.join(store, "result_*.npy"))}
    assert after == before


def test_a_store_with_one_long_axis_reads_its_own_metadata_back(tmp_path):
    # issue 40: an axis of about 43,000 values made sweep.json larger than the fixed 1 MiB
    # read limit, and the store refused itself as damaged on its first run; 10^5 values here
    c = np.linspace(500.0, 1500.0, 10**5)
    first = isd.sweep("passive", c=c, store=tmp_path / "s")
    meta = (tmp_path / "s" / "sweep.json").stat().st_size
    assert meta > 1 << 20                                   # the case is exercised
    again = isd.sweep("passive", c=c, store=tmp_path / "s")   # resumed: read back, not refused
    np.testing.assert_array_equal(np.asarray(again["body_acceleration"]),
                                  np.asarray(first["body_acceleration"]))
    # the store's values against the route without a store (chunks assembled, not altered)
    np.testing.assert_array_equal(np.asarray(first["dynamic_tire_load"]),
                                  isd.h2_rms("passive", {"c": c}).dynamic_tire_load)
