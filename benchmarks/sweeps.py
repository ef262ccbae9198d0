"""Sweep speed: the 201 x 201 (e, p) grid of the paper's section 5, and a 10^7-point sweep.

Usage (from the repository root, after ``pip install .``)::

    python benchmarks/sweeps.py            # includes the 10^7-point sweep (~10 s, ~650 MB of disk)
    python benchmarks/sweeps.py --quick    # only the 201 x 201 grids

The large sweep runs chunked into a temporary store on disk, with a progress
line; the peak memory traced by ``tracemalloc`` shows that it stays bounded.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import sys
import resource
import shutil
import tempfile
import time
import tracemalloc

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd
import isd_control.paper as paper


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the tables into section 'sweeps' of this page")
    args = ap.parse_args(argv)
    with docs_tables.tee_into_docs(args.docs, 'sweeps'):
        paper.section5_study("series", n=11)                       # warm up
        print("| sweep | points | wall [s] | per point [us] |")
        print("|---|---:|---:|---:|")
        for layout in ("series", "parallel"):
            best = np.inf
            for _ in range(3):
                t0 = time.perf_counter()
                paper.section5_study(layout, n=201)
                best = min(best, time.perf_counter() - t0)
            print(f"| {layout}, 201 x 201 (e, p) | {201 * 201:,} | {best:.3f} | {best / 201**2 * 1e6:.3f} |")
        if args.quick:
            return
        store = tempfile.mkdtemp(prefix="isd_sweep_")
        try:
            tracemalloc.start()
            t0 = time.perf_counter()
            res = isd.sweep("series", None, e=np.linspace(0, 0.1, 1000), p=np.linspace(0.005, 0.03, 1000),
                            c=np.linspace(400, 4000, 10), store=store, progress=True)
            wall = time.perf_counter() - t0
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            n = int(np.prod(res.shape))
            print(f"| series, 1000 x 1000 x 10 (e, p, c), disk store | {n:,} | {wall:.2f} "
                  f"| {wall / n * 1e6:.3f} |")
            print(f"\n10^7 sweep: peak traced memory {peak / 2**20:.0f} MiB, process max RSS "
                  f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB "
                  f"(results memory-mapped from the store)")
        finally:
            shutil.rmtree(store, ignore_errors=True)


if __name__ == "__main__":
    main()
