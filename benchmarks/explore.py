"""The explorer's update time per slider move, against the computation alone, in one run.

Usage (from the repository root, after ``pip install ".[notebook]"``)::

    python benchmarks/explore.py

A slider of `isd_control.explore` is moved (its value set, as the browser does) and the
time until the read-outs and the gain plot are updated is measured, best of repetitions,
for the quarter car (the paper's series layout) and the half car; with the plot, the time
includes rendering the figure to PNG, as a notebook's inline display does. Baseline, in the same run:
the computation alone (`explorer_state` and `explorer_gains`, no widgets, no drawing). The
goal of issue 23: under 50 ms per move for the quarter car.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import contextlib
import io
import sys
import time

import matplotlib

matplotlib.use("Agg")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd  # noqa: E402
from isd_control.app.explore import explorer_gains, explorer_state  # noqa: E402


def _best(fn, reps):
    fn()
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=20, help="moves per case (default 20)")
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the table into section 'explore' of this page")
    args = ap.parse_args(argv)
    with docs_tables.tee_into_docs(args.docs, "explore"):
        print("| vehicle | slider move, read-outs only | slider move with the gain plot | "
              "computation alone (baseline) | widgets and drawing over the computation |")
        print("|---|---:|---:|---:|---:|")
        for label, layout, name, values in (
                ("quarter car (series)", "series", "c", (1200.0, 1800.0)),
                ("half car (series / series)", isd.HalfCar("series", "series"), "c",
                 (1200.0, 1800.0))):
            quiet = isd.explore(layout, plot=False)
            with contextlib.redirect_stdout(io.StringIO()):
                full = isd.explore(layout)
            flip = [0]

            def move(ex):
                flip[0] ^= 1
                with contextlib.redirect_stdout(io.StringIO()):   # display() outside a kernel
                    ex.sliders[name].value = values[flip[0]]
                if ex.plot is not None:                           # what the inline display does
                    ex._figure.savefig(io.BytesIO(), format="png")

            t_quiet = _best(lambda: move(quiet), args.reps)
            t_full = _best(lambda: move(full), args.reps)
            design = full.design
            t_base = _best(lambda: (explorer_state(full.objective, design),
                                    explorer_gains(full.objective, design)), args.reps)
            print(f"| {label} | {t_quiet * 1e3:.1f} ms | {t_full * 1e3:.1f} ms | "
                  f"{t_base * 1e3:.1f} ms | {t_full / t_base:.1f}x |")


if __name__ == "__main__":
    main()
