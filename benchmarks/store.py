"""Store overhead: constant per chunk from 250 to 4,000 chunks, and bounded memory for 4x10^7 points.

Usage (from the repository root, after ``pip install .``)::

    python benchmarks/store.py            # the chunk scan and the 4x10^7-point sweep (~2 GB disk)
    python benchmarks/store.py --quick    # the chunk scan only, at 250 .. 2,000 chunks

The same 10^6-point sweep runs once in memory (the baseline) and into a fresh disk store
cut into 250 .. 4,000 chunks; the store's overhead per chunk is the difference of the
two walls over the number of chunks, and its ratio to the 250-chunk overhead says
whether it is constant (1) or grows with the chunks (the 0.3.0 store rewrote its whole
ledger at every chunk and reread it for every missing chunk in the final wait; issue 22
measured 2.6 s at 250 chunks and 14.2 s at 2,000 for this size). The large sweep runs in a fresh process, whose peak resident memory
(``ru_maxrss``) includes the interpreter and numpy.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd

E, P = np.linspace(0.0, 0.1, 1000), np.linspace(0.005, 0.03, 1000)     # 10^6 points

LARGE = r"""
import glob, json, os, resource, sys, time
import numpy as np
import isd_control as isd
t0 = time.perf_counter()
res = isd.sweep("series", None, e=np.linspace(0.0, 0.1, 1000), p=np.linspace(0.005, 0.03, 1000),
                c=np.linspace(400.0, 4000.0, 40), store=sys.argv[1])
wall = time.perf_counter() - t0
check = float(np.asarray(res["body_acceleration"][-1, -1, -1]))
disk = sum(os.path.getsize(f) for f in glob.glob(os.path.join(sys.argv[1], "result_*.npy")))
rss_sweep = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
# what the command line does after it (sweep --store --out): each quantity's minimum, in
# blocks, and the npz streamed to disk: the peak must not grow by the grid's size
t0 = time.perf_counter()
minima = {k: res.minimum(k)[0] for k in res.data}
with open(os.path.join(sys.argv[1], "out.npz"), "wb") as f:
    res.write_npz(f)
summary = time.perf_counter() - t0
print(json.dumps({"points": int(np.prod(res.shape)), "wall": wall, "check": check, "disk": disk,
                  "rss": rss_sweep, "summary": summary, "minimum": minima["body_acceleration"],
                  "rss_after": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))
"""


def _wall(chunk_size, store):
    t0 = time.perf_counter()
    res = isd.sweep("series", None, e=E, p=P, chunk_size=chunk_size, store=store)
    wall = time.perf_counter() - t0
    return wall, res


def chunk_scan(counts, repeats=2):
    """Rows (chunks, wall, overhead per chunk, ratio to the first) for a 10^6-point sweep."""
    base = min(_wall(1 << 20, None)[0] for _ in range(repeats))     # in memory: the baseline
    rows = []
    for n in counts:
        size = -(-E.size * P.size // n)
        walls = []
        for _ in range(repeats):
            store = tempfile.mkdtemp(prefix="isd_store_bench_")
            try:
                wall, res = _wall(size, store)
                walls.append(wall)
            finally:
                shutil.rmtree(store, ignore_errors=True)
        wall = min(walls)
        rows.append({"chunks": n, "wall": wall, "per_chunk": (wall - base) / n})
    for r in rows:
        r["ratio"] = r["per_chunk"] / rows[0]["per_chunk"]
    return base, rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the tables into section 'store' of this page")
    args = ap.parse_args(argv)
    with docs_tables.tee_into_docs(args.docs, "store"):
        _wall(1 << 20, None)                                    # warm up
        counts = (250, 500, 1000, 2000) if args.quick else (250, 500, 1000, 2000, 4000)
        base, rows = chunk_scan(counts)
        print(f"10^6-point sweep (series, e x p), in memory (baseline): {base:.2f} s\n")
        print("| chunks | wall with store [s] | store overhead per chunk [ms] | ratio to 250 |")
        print("|---:|---:|---:|---:|")
        for r in rows:
            print(f"| {r['chunks']:,} | {r['wall']:.2f} | {r['per_chunk'] * 1e3:.3f} "
                  f"| {r['ratio']:.2f} |")
        if args.quick:
            return
        store = tempfile.mkdtemp(prefix="isd_store_bench_")
        try:
            out = subprocess.run([sys.executable, "-c", LARGE, store], check=True,
                                 capture_output=True, text=True).stdout
            big = json.loads(out)
        finally:
            shutil.rmtree(store, ignore_errors=True)
        ref = isd.h2_rms("series", {"c": 4000.0, "e": 0.1, "p": 0.03}).body_acceleration
        assert big["check"] == ref, (big["check"], ref)         # the last point, by the scalar route
        print(f"\n{big['points']:,}-point sweep (series, e x p x c) into a store, fresh process: "
              f"{big['wall']:.1f} s, peak resident memory {big['rss'] / 2**20:.0f} MiB "
              f"(the assembled results are {big['disk'] / 2**20:.0f} MiB on disk, memory-mapped); "
              f"then its summary (the minima, in blocks) and the npz streamed out as "
              f"`sweep --store --out` does: {big['summary']:.1f} s, peak resident memory "
              f"{big['rss_after'] / 2**20:.0f} MiB")


if __name__ == "__main__":
    main()
