"""Fault injection (issue 22): links, pipes, devices and folders planted in stores and report
folders, reused pids, a full disk, foreign files. Every case ends in the exact uninterrupted
result or a clear error naming the parameter, never in data written outside the folder, a
hang, or a file of the user's deleted."""

import contextlib
import errno
import glob
import json
import os
import shutil
import subprocess
import sys
import warnings

import numpy as np
import pytest

import isd_control as isd
import isd_control.app.sweeps as sweeps_mod
from isd_control.app._report import check_report_folder, write_report_folder
from isd_control.app.store import ChunkStore, StoreWarning

E = np.linspace(0.0, 0.1, 40)
P = np.linspace(0.005, 0.03, 30)
CHUNK = 40                               # 30 chunks


@pytest.fixture(scope="module")
def ref():
    """The sweep in memory, no store: what every store run must return exactly."""
    return isd.sweep("series", {"c": 1317.0}, e=E, p=P, chunk_size=CHUNK)


def stored(path):
    return isd.sweep("series", {"c": 1317.0}, e=E, p=P, chunk_size=CHUNK, store=str(path))


def assert_exact(res, ref):
    for name in ref.data:
        np.testing.assert_array_equal(np.asarray(res[name]), ref[name])


@contextlib.contextmanager
def deadline(seconds=60):
    """Fail instead of hanging: a FIFO's open blocks forever without the store's checks, and
    Python restarts an interrupted open (PEP 475), so a signal cannot end it; faulthandler
    ends the process (the test then fails as crashed) with the stack of the hang."""
    import faulthandler
    faulthandler.dump_traceback_later(seconds, exit=True)
    try:
        yield
    finally:
        faulthandler.cancel_dump_traceback_later()


@pytest.fixture
def victim(tmp_path):
    """A file outside the store that a planted link points to: it must never change."""
    f = tmp_path / "victim.txt"
    f.write_text("the user's file")
    os.chmod(f, 0o600)
    yield f
    assert f.read_text() == "the user's file" and (f.stat().st_mode & 0o777) == 0o600


# -- links, pipes, devices and folders in a store --------------------------------------
@pytest.mark.parametrize("name", [".tmp_result_body_acceleration.npy",
                                  "result_body_acceleration.npy", "chunk_000003.npy",
                                  "chunk_000003.claim", "results.json", ".writer-" + "ab" * 16])
def test_a_planted_link_is_never_written_through(tmp_path, victim, ref, name):
    # issue 22 (4): a planted .tmp_result_ link had result data written into its target
    store = tmp_path / "store"
    stored(store)
    for f in glob.glob(str(store / "result_*.npy")) + [str(store / "results.json")]:
        os.remove(f)                                          # force a re-assembly
    if os.path.lexists(store / name):
        os.remove(store / name)
    os.symlink(victim, store / name)
    with warnings_allowed():
        assert_exact(stored(store), ref)
    assert not os.path.islink(store / name)          # replaced or removed, never followed


@contextlib.contextmanager
def warnings_allowed():
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StoreWarning)
        yield


def test_a_dangling_lock_link_creates_nothing_outside(tmp_path):
    # issue 22 (4): a dangling .lock link made the store create a file outside it
    store = tmp_path / "store"
    store.mkdir()
    outside = tmp_path / "created_outside"
    os.symlink(outside, store / ".lock")
    with pytest.raises(isd.ParameterError, match=r"'store'.*symbolic link at \.lock"):
        stored(store)
    assert not os.path.lexists(outside)


@pytest.mark.parametrize("make", ["folder", "fifo"])
def test_a_lock_that_is_not_a_file_is_refused(tmp_path, make):
    store = tmp_path / "store"
    store.mkdir()
    (store / ".lock").mkdir() if make == "folder" else os.mkfifo(store / ".lock")
    with deadline(), pytest.raises(isd.ParameterError, match=r"'store'.*\.lock"):
        stored(store)


@pytest.mark.parametrize("make", ["fifo", "dev_zero", "dangling", "oversized"])
def test_a_chunk_that_is_not_a_chunk_is_recomputed(tmp_path, ref, make):
    # issue 22 (7): a FIFO chunk hung forever, one linked to /dev/zero exhausted memory
    store = tmp_path / "store"
    stored(store)
    chunk = store / "chunk_000003.npy"
    os.remove(chunk)
    for f in glob.glob(str(store / "result_*.npy")):
        os.remove(f)
    if make == "fifo":
        os.mkfifo(chunk)
    elif make == "dev_zero":
        os.symlink("/dev/zero", chunk)
    elif make == "dangling":
        os.symlink(tmp_path / "nowhere", chunk)
    else:
        with open(chunk, "wb") as f:                          # sparse: no real disk used
            f.truncate(1 << 34)
    with deadline(), pytest.warns(StoreWarning, match="chunk_000003.npy"):
        res = stored(store)
    assert_exact(res, ref)
    assert chunk.is_file() and not chunk.is_symlink() and chunk.stat().st_size < 10_000


@pytest.mark.parametrize("name", ["chunk_000003.npy", "result_body_acceleration.npy"])
def test_a_folder_where_a_file_belongs_is_refused_and_kept(tmp_path, name):
    store = tmp_path / "store"
    stored(store)
    for f in glob.glob(str(store / "result_*.npy")):
        os.remove(f)
    target = store / name
    if os.path.lexists(target):
        os.remove(target)
    target.mkdir()
    (target / "mine.txt").write_text("kept")
    with warnings_allowed(), pytest.raises(isd.ParameterError, match=f"'store'.*folder at {name}"):
        stored(store)
    assert (target / "mine.txt").read_text() == "kept"


def test_a_ledger_of_the_wrong_types_is_damage_not_a_crash(tmp_path, ref):
    store = tmp_path / "store"
    stored(store)
    for text in ['[1, 2]', '{"body_acceleration": 5}', '"x"', 'null', '{"a": {}}']:
        (store / "results.json").write_text(text)
        assert_exact(stored(store), ref)
    (store / "chunk_000004.npy").write_bytes(b"short")          # shorter than its seal
    for f in glob.glob(str(store / "result_*.npy")):
        os.remove(f)
    with pytest.warns(StoreWarning, match="chunk_000004.npy.*checksum mismatch"):
        assert_exact(stored(store), ref)


def test_a_chunk_moved_with_its_seal_does_not_pass(tmp_path, ref):
    # issue 22 (8): a chunk and its ledger entry edited together passed verification
    store = tmp_path / "store"
    stored(store)
    for f in glob.glob(str(store / "result_*.npy")):
        os.remove(f)
    # chunk 5, sealed as chunk 5, put at 3: a seal of the bytes alone would pass
    shutil.copyfile(store / "chunk_000005.npy", store / "chunk_000003.npy")
    with pytest.warns(StoreWarning, match="chunk_000003.npy.*checksum mismatch"):
        assert_exact(stored(store), ref)


def test_a_chunk_of_another_sweep_with_its_seal_does_not_pass(tmp_path, ref):
    a, b = tmp_path / "a", tmp_path / "b"
    stored(a)
    isd.sweep("series", {"c": 1317.0}, e=E, p=P + 1e-4, chunk_size=CHUNK, store=str(b))
    for f in glob.glob(str(a / "result_*.npy")):
        os.remove(f)
    shutil.copyfile(b / "chunk_000003.npy", a / "chunk_000003.npy")
    with pytest.warns(StoreWarning, match="checksum mismatch"):
        assert_exact(stored(a), ref)


# -- claims: pid reuse and live writers ------------------------------------------------
HOLDER = r"""
import sys, time
from isd_control.app.store import ChunkStore
st = ChunkStore(sys.argv[1], "0" * 64, {"unit": True}, ["x"])
assert st.claim(2)
print("claimed", flush=True)
time.sleep(float(sys.argv[2]))
"""


def _holder(path, seconds):
    proc = subprocess.Popen([sys.executable, "-c", HOLDER, str(path), str(seconds)],
                            stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "claimed"
    return proc


def test_a_claim_is_alive_while_its_writer_is_and_not_a_moment_longer(tmp_path):
    st = ChunkStore(tmp_path / "s", "0" * 64, {"unit": True}, ["x"])
    assert st.claim(0) and st.claim(0)               # our own claim may be taken again
    proc = _holder(st.path, 60)
    try:
        assert not st.claim(2)                       # a live other writer's claim is respected
        (who,) = st.claimants([0, 1, 2])
        assert who["pid"] == proc.pid and who["chunks"] == [2]
    finally:
        proc.kill()
        proc.wait()
    assert st.claim(2)                               # its writer died: the claim is stale
    st.save(0, np.zeros((2, 1)))
    assert not st.claim(0) and st.completed() == {0}
    token = st._token
    st.close()
    assert not glob.glob(os.path.join(st.path, "*.claim"))   # closing releases our claims
    assert not os.path.exists(os.path.join(st.path, ".writer-" + token))
    ChunkStore(st.path, "0" * 64, {"unit": True}, ["x"])    # the killed writer's file: cleaned
    assert not glob.glob(os.path.join(st.path, ".writer-*"))


@pytest.mark.parametrize("content", ["pid", "old format", "garbage", "fifo", "link"])
def test_a_stale_claim_whose_pid_is_reused_is_taken_over(tmp_path, ref, content, victim,
                                                         monkeypatch):
    # issue 22 (6): a stale claim naming a pid that now belongs to a live process (here: this
    # one, and our parent) made every resume wait forever
    store = tmp_path / "store"
    stored(store)
    for f in glob.glob(str(store / "chunk_00000[3-5].*")):
        os.remove(f)
    for f in glob.glob(str(store / "result_*.npy")):
        os.remove(f)
    dead = "ab" * 16                                 # a writer token nobody holds
    for i in (3, 4, 5):
        claim = store / f"chunk_{i:06d}.claim"
        if content == "pid":
            claim.write_text(json.dumps({"token": dead, "pid": os.getppid(), "host": "h"}))
        elif content == "old format":
            claim.write_text(str(os.getpid()))        # the 0.3.0 claim: a bare live pid
        elif content == "garbage":
            claim.write_text("\x00\xff{")
        elif content == "fifo":
            os.mkfifo(claim)
        else:
            os.symlink(victim, claim)
    (store / f".writer-{dead}").write_text("left by a killed writer")
    # taken over at once: any wait for the claims' writers warns after WAIT_NOTICE, made
    # short and an error (it was a wall-clock bound of 15 s, issue 27 audit: a timing
    # assertion); the deadline only stops a hang
    monkeypatch.setattr(sweeps_mod, "WAIT_NOTICE", 0.2)
    with deadline(30), warnings.catch_warnings():
        warnings.filterwarnings("error", message=".*waiting for", category=StoreWarning)
        assert_exact(stored(store), ref)
    assert not glob.glob(str(store / "*.claim")) and not glob.glob(str(store / ".writer-*"))


@pytest.mark.slow
def test_a_sweep_waiting_on_a_live_writer_says_for_whom(tmp_path, ref, monkeypatch):
    # the holder claims chunk 2 of a unit store: use a real sweep store instead
    store = tmp_path / "store"
    stored(store)
    for f in glob.glob(str(store / "chunk_000002.*")) + glob.glob(str(store / "result_*.npy")):
        os.remove(f)
    meta = json.loads((store / "sweep.json").read_text())
    holder = subprocess.Popen([sys.executable, "-c", HOLDER.replace(
        '"0" * 64, {"unit": True}, ["x"]', "sys.argv[3], {}, []"), str(store), "2.0",
        meta["fingerprint"]], stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "claimed"
    monkeypatch.setattr(sweeps_mod, "WAIT_NOTICE", 0.2)
    with deadline(60), pytest.warns(StoreWarning, match=rf"waiting for 1 of 30 chunks.*"
                                                      rf"chunks 2 by pid {holder.pid}"):
        res = stored(store)                          # waits, then takes over when it exits
    holder.wait()
    assert_exact(res, ref)


# -- a full disk -----------------------------------------------------------------------
def test_no_space_while_assembling_is_an_error_and_the_store_resumes(tmp_path, ref, monkeypatch):
    # issue 22 (9): a full disk during assembly killed the process with SIGBUS (mmap write)
    store = tmp_path / "store"

    def full(fd, offset, length):
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr(os, "posix_fallocate", full)
    with pytest.raises(isd.ParameterError, match=r"'store'.*no space left.*bytes needed"):
        stored(store)
    monkeypatch.undo()
    assert len(glob.glob(str(store / "chunk_*.npy"))) == 30      # the chunks were kept
    assert not glob.glob(str(store / ".tmp*"))
    assert_exact(stored(store), ref)


def _tmpfs(path, size):
    path.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)],
                       capture_output=True, text=True)
    if r.returncode:
        pytest.skip(f"cannot mount a tmpfs here (needs root): {r.stderr.strip()}")


def _used(path):
    st = os.statvfs(path)
    return (st.f_blocks - st.f_bfree) * st.f_frsize


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="needs root to mount")
def test_a_really_full_disk_during_assembly_then_resume(tmp_path, ref):
    # a real file system that fills up: a small tmpfs, where an mmap write would be SIGBUS
    mnt = tmp_path / "small"
    _tmpfs(mnt, "4m")
    try:
        stored(mnt / "store")
        results = glob.glob(str(mnt / "store" / "result_*.npy"))
        before = _used(mnt)
        for f in results:
            os.remove(f)
        need = before - _used(mnt)                  # what the results take on this disk
        # room for everything but half the results
        subprocess.run(["mount", "-o", f"remount,size={_used(mnt) + need // 2}", str(mnt)],
                       check=True)
        # the disk fills after the sweep's free-space check (another writer took the space):
        # the check is skipped in the child, so that the assembly itself meets ENOSPC
        code = ("import sys, numpy as np, isd_control as isd, isd_control.app.sweeps as S\n"
                "S.check_sweep_size = lambda *a, **k: None\n"
                "try:\n"
                "    isd.sweep('series', {'c': 1317.0}, e=np.linspace(0.0, 0.1, 40),"
                f" p=np.linspace(0.005, 0.03, 30), chunk_size={CHUNK}, store=sys.argv[1])\n"
                "except isd.ParameterError as err:\n"
                "    print(err); sys.exit(3)\n")
        r = subprocess.run([sys.executable, "-c", code, str(mnt / "store")], capture_output=True,
                           text=True, timeout=120)
        assert r.returncode == 3, (r.returncode, r.stderr[-2000:])   # not SIGBUS (-7), no crash
        assert "no space left" in r.stdout and str(mnt / "store") in r.stdout
        assert not glob.glob(str(mnt / "store" / ".tmp*"))
        subprocess.run(["mount", "-o", "remount,size=4m", str(mnt)], check=True)
        assert_exact(stored(mnt / "store"), ref)
    finally:
        subprocess.run(["umount", "-l", str(mnt)])


# -- report folders --------------------------------------------------------------------
def _report(F, text="report"):
    F.write("report.md", text.encode())
    F.write("table.csv", b"a,b\n1,2\n")
    F.manifest({"generator": "isd_control test"})


def _tree(path):
    return {os.path.relpath(os.path.join(d, f), path): open(os.path.join(d, f), "rb").read()
            for d, _, files in os.walk(path) for f in files}


def test_a_previous_unchanged_report_is_replaced(tmp_path):
    out = tmp_path / "r"
    write_report_folder(out, _report)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["format"] == "isd_control report" and manifest["format_version"] == 1
    os.remove(out / "table.csv")                     # a listed file deleted: nothing is lost
    write_report_folder(out, lambda F: _report(F, "second"))
    assert (out / "report.md").read_text() == "second"
    assert sorted(os.listdir(tmp_path)) == ["r"]     # no debris


@pytest.mark.parametrize("case", ["notes added", "table edited", "foreign manifest",
                                  "manifest of another tool", "listed file is a link",
                                  "manifest escapes the folder"])
def test_a_report_folder_with_anything_not_ours_is_refused(tmp_path, case, victim):
    # issue 22 (2): any folder with a manifest.json was taken for a previous report and wiped
    out = tmp_path / "r"
    write_report_folder(out, _report)
    if case == "notes added":
        (out / "notes.txt").write_text("my notes")
        match = "not the report's: notes.txt"
    elif case == "table edited":
        (out / "table.csv").write_text("a,b\n1,3\n")
        match = "changed since it was written: table.csv"
    elif case == "foreign manifest":
        (out / "manifest.json").write_text('{"files": {}}')
        match = "not an isd_control report's"
    elif case == "manifest of another tool":
        m = json.loads((out / "manifest.json").read_text())
        m["format"] = "someone else's"
        (out / "manifest.json").write_text(json.dumps(m))
        match = "not an isd_control report's"
    elif case == "listed file is a link":
        os.remove(out / "table.csv")
        os.symlink(victim, out / "table.csv")
        match = "changed since it was written: table.csv"
    else:
        m = json.loads((out / "manifest.json").read_text())
        m["files"]["../victim.txt"] = "0" * 64
        (out / "manifest.json").write_text(json.dumps(m))
        match = "not an isd_control report's"
    before = _tree(out)
    with pytest.raises(isd.ParameterError, match=rf"'out'.*{match}"):
        check_report_folder(out)
    with pytest.raises(isd.ParameterError, match="'out'"):
        write_report_folder(out, lambda F: _report(F, "second"))
    assert _tree(out) == before
    assert sorted(os.listdir(tmp_path)) == sorted(["r", "victim.txt"])


def test_files_added_during_the_run_stop_the_swap(tmp_path):
    out = tmp_path / "r"
    write_report_folder(out, _report)

    def slow_render(F):
        (out / "added_meanwhile.txt").write_text("mine")   # the user writes during the run
        _report(F, "second")
    with pytest.raises(isd.ParameterError, match="added_meanwhile.txt"):
        write_report_folder(out, slow_render)
    assert (out / "added_meanwhile.txt").read_text() == "mine"
    assert (out / "report.md").read_text() == "report"
    assert sorted(os.listdir(tmp_path)) == ["r"]


@pytest.mark.parametrize("case", ["link to a report", "dangling link", "read-only empty"])
def test_a_link_or_read_only_target_is_refused_without_debris(tmp_path, case):
    # issue 22 (5): a link target was replaced by a real folder and left a .link.old-* link
    real = tmp_path / "real"
    out = tmp_path / "out"
    if case == "link to a report":
        write_report_folder(real, _report)
        os.symlink(real, out)
        match = "symbolic link"
    elif case == "dangling link":
        os.symlink(tmp_path / "nowhere", out)
        match = "symbolic link"
    else:
        out.mkdir()
        os.chmod(out, 0o555)
        match = "read-only"
    listing = sorted(os.listdir(tmp_path))
    try:
        with pytest.raises(isd.ParameterError, match=rf"'out'.*{match}"):
            write_report_folder(out, _report)
        from isd_control.cli import main
        assert main(["atlas", "--max-elements", "1", "--no-progress", "--out", str(out)]) == 2
    finally:
        if not out.is_symlink():
            os.chmod(out, 0o755)
    assert sorted(os.listdir(tmp_path)) == listing


def test_a_forked_child_takes_the_lock_and_claims_of_its_own(tmp_path):
    # a flock belongs to the open file: a child sharing the parent's descriptor would think
    # it holds the parent's lock, and the parent's claims would look like its own
    st = ChunkStore(tmp_path / "s", "0" * 64, {"unit": True}, ["x"])
    assert st.claim(0)
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:                                   # the child: report, then exit at once
        try:
            os.close(r)
            ok = (not st.claim(0)) and st.claim(1)     # the parent's claim is another's
            os.write(w, b"1" if ok else b"0")
        finally:
            os._exit(0)
    os.close(w)
    assert os.read(r, 1) == b"1"
    os.waitpid(pid, 0)
    os.close(r)
    assert st.claim(1)                             # the child is gone: its claim is stale


def _dead_pid():
    """A pid that no process has now (a child that has exited and been reaped)."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def _killed_between_the_renames(tmp_path, tag=None):
    """The state kill -9 leaves after the swap's first rename: the only copy of the previous
    report moved aside as .r.old-<dead pid>-*, nothing at r."""
    out = tmp_path / "r"
    write_report_folder(out, _report)
    before = _tree(out)
    aside = tmp_path / f".r.old-{tag or _dead_pid()}-x1"
    out.rename(aside)
    return out, aside, before


def _failing_render(F):
    F.write("report.md", b"half")
    raise KeyboardInterrupt                       # killed while rendering


def test_issue_40_an_empty_folder_made_at_the_name_does_not_cost_the_previous_report(tmp_path):
    # the audit's sequence: killed between the renames; the user makes an empty folder at
    # the name; the next run is killed while rendering. Before, that run deleted the only
    # copy at its start ("an empty folder passes the ownership check") and nothing was left.
    out, aside, before = _killed_between_the_renames(tmp_path)
    out.mkdir()
    with pytest.raises(KeyboardInterrupt):
        write_report_folder(out, _failing_render)
    assert _tree(out) == before and not aside.exists()
    # and a complete new report replaces it as usual
    write_report_folder(out, lambda F: _report(F, "second"))
    assert (out / "report.md").read_text() == "second"
    assert sorted(os.listdir(tmp_path)) == ["r"]


def test_issue_40_the_aside_copy_is_kept_beside_a_folder_that_is_not_ours(tmp_path):
    # someone else's folder at the name: the next run refuses it, and the aside copy (a
    # complete report of ours) is not deleted either
    out, aside, before = _killed_between_the_renames(tmp_path)
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(isd.ParameterError, match="notes.txt"):
        write_report_folder(out, _report)
    assert _tree(aside) == before and (out / "notes.txt").read_text() == "mine"


def test_issue_40_planted_links_of_leftover_names_are_removed_not_followed(tmp_path):
    # a link named like an aside copy was renamed into place; one named like a half-built
    # folder was never removed: both are unlinked now, their targets untouched
    target = tmp_path / "elsewhere"
    target.mkdir()
    (target / "keep.txt").write_text("keep")
    pid = _dead_pid()
    for kind in ("old", "building"):
        os.symlink(target, tmp_path / f".r.{kind}-{pid}-x2")
    write_report_folder(tmp_path / "r", _report)
    assert sorted(os.listdir(tmp_path)) == ["elsewhere", "r"]
    assert (target / "keep.txt").read_text() == "keep"
    assert (tmp_path / "r" / "report.md").read_text() == "report"


def test_issue_40_a_leftover_of_another_pid_namespace_is_not_judged(tmp_path):
    # a run in another container on the same folder: its pid means nothing here, so its
    # build folder is left alone (it was deleted while that run was live)
    other = tmp_path / f".r.building-{_dead_pid()}-ns1-x3"
    other.mkdir()
    (other / "report.md").write_text("theirs, live")
    write_report_folder(tmp_path / "r", _report)
    assert (other / "report.md").read_text() == "theirs, live"
