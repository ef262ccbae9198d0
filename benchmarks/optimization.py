"""The paper's full GA (population 40, stop after 200 stalled generations) for both layouts.

Usage (from the repository root, after ``pip install .``)::

    python benchmarks/optimization.py

Wall time of each GA run through the fast batched path, measured; and the
cost the same run would have through the python-control path (this
package's ``method="control"``) and through python-control transfer-function
algebra, estimated in the same run as the number of evaluations times the
measured cost of one evaluation on each path.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd  # noqa: E402
from baselines import tf_algebra_rms  # noqa: E402


def _per_eval(fn, n):
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", metavar="PATH",
                    help="also write the tables into section 'optimization' of this page")
    args = ap.parse_args(argv)
    with docs_tables.tee_into_docs(args.docs, 'optimization'):
        t_ctrl = _per_eval(lambda: isd.h2_rms("series", method="control"), 100)
        t_tf = _per_eval(lambda: tf_algebra_rms(1317.0, isd.inertance(0.046, 0.015)), 10)
        print("| layout | GA wall [s] | generations | evaluations | J | feasible "
              "| control path, est. [s] | tf-algebra, est. [s] |")
        print("|---|---:|---:|---:|---:|---|---:|---:|")
        total = 0.0
        for layout in ("series", "parallel"):
            t0 = time.perf_counter()
            res = isd.optimize(layout, seed=0, certify_result=False)
            wall = time.perf_counter() - t0
            total += wall
            print(f"| {layout} | {wall:.2f} | {res.n_generations} | {res.n_evaluations} "
                  f"| {res.objective:.5g} | {'yes' if res.feasible else 'no'} "
                  f"| {res.n_evaluations * t_ctrl:.1f} | {res.n_evaluations * t_tf:.0f} |")
        print(f"\nboth layouts: {total:.2f} s (goal: under 5 s); one evaluation: control path "
              f"{t_ctrl * 1e6:.0f} us, tf-algebra {t_tf * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
