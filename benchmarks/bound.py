"""The positive-real bound per degree beside the atlas's structures, and its cost, in one run.

Usage (from the repository root)::

    python benchmarks/bound.py [--quick] [--docs docs/performance.md]

For each degree n, `optimize_positive_real` (eq. (11), the paper's car and road, default
search: differential evolution, then descents from the series layout, from every atlas
structure of up to n + 1 elements the class holds and from 32 Sobol points) gives the best
found J_n, with the start it descends from, realized by
`realize` (its element count and method; its H2 values recomputed through python-control).
Beside it, in the same run, the atlas's route for the structures the bound is compared with
(`optimize_structure`): the series layout k ∥ (b — c) and the best structure of up to five
elements, k ∥ (b — (c1 ∥ (c2 — k1))). The time ratio is bound / the atlas's route for one
structure (named baseline: the five-element structure's optimization).
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_tables  # noqa: E402
import isd_control as isd  # noqa: E402
from isd_control.optimization.atlas import optimize_structure  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="degree 1 only, a short search (a smoke run)")
    ap.add_argument("--docs", metavar="PATH", help="also write the table into section 'bound' of this page")
    args = ap.parse_args(argv)
    degrees = (1,) if args.quick else (1, 2, 3)
    search = {"maxiter": 40, "starts": 2} if args.quick else {}
    with docs_tables.tee_into_docs(args.docs, "bound"):
        rows = []
        for name in ("k ∥ (b — c)", "k ∥ (b — (c1 ∥ (c2 — k1)))"):
            t0 = time.perf_counter()
            e = optimize_structure(isd.Structure.named(name))
            rows.append((name, e.objective, time.perf_counter() - t0))
        base_time = rows[-1][2]
        print("| strut | J (eq. 11) | feasible | best found from | global search minus best "
              "other start | realized as | time [s] | time / atlas route |")
        print("|---|---:|:---:|---|---:|---|---:|---:|")
        for name, J, t in rows:
            print(f"| atlas: {name} | {J:.6f} | yes | | | itself | {t:.2f} | "
                  f"{t / base_time:.2f} |")
        for n in degrees:
            t0 = time.perf_counter()
            res = isd.optimize_positive_real(degree=n, seed=0, **search)
            t = time.perf_counter() - t0
            r = isd.realize(res.Z)
            strut = isd.parallel(isd.Spring(isd.DEFAULT_VEHICLE["k"]), r.network)
            ctl = isd.h2_rms(strut, method="control").as_array()
            agree = float(np.max(np.abs(ctl / np.array(list(res.rms.values())) - 1)))
            print(f"| PR bound, degree {n} | {res.objective:.6f} | {'yes' if res.feasible else 'no'} | "
                  f"{res.start} | {res.gap:.3g} | {r.method}, {r.n_elements} elements (H2 via python-control "
                  f"within {agree:.1e}) | {t:.2f} | {t / base_time:.2f} |")
        print()
        print("The bound of degree n is never above an atlas structure it starts from (each "
              "structure of up to n + 1 elements the class holds, at its optimum), and below "
              "every structure k ∥ X whose X has degree <= n that the search reaches (the series "
              "layout: degree 1; the five-element structure: degree 2). It is the best found "
              "from its starts, not a proven optimum.")


if __name__ == "__main__":
    main()
