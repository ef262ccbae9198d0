"""asv suite: the same measurements as benchmarks/run.py, in asv's conventions.

Run with ``asv run --python=same --quick`` from the repository root (asv.conf.json
uses the current environment; install the package first).
"""

import numpy as np

import isd_control as isd
import isd_control.paper as paper


def _params(n):
    rng = np.random.default_rng(1)
    return {"e": rng.uniform(0.0, 0.1, n), "c": 4000.0 * (1.0 - rng.random(n)),
            "p": rng.uniform(0.005, 0.03, n)}


class FastPath:
    """Per-call time of the batched fast path (divide by the batch size for per-set time)."""

    params = [1, 100, 10_000, 1_000_000]
    param_names = ["batch"]
    timeout = 120

    def setup(self, n):
        self.p = _params(n) if n > 1 else {k: float(v[0]) for k, v in _params(1).items()}

    def time_h2_rms(self, n):
        isd.h2_rms("series", self.p)

    def peakmem_h2_rms(self, n):
        isd.h2_rms("series", self.p)


class ControlPath:
    """One design through python-control's state space and control.lyap."""

    def time_h2_rms_control(self):
        isd.h2_rms("series", method="control")


class Optimization:
    """The paper's GA, series layout."""

    timeout = 120

    def time_ga_series(self):
        isd.optimize("series", seed=0, certify_result=False)


class Sweep:
    """The 201 x 201 (e, p) grid of section 5."""

    def time_section5_series(self):
        paper.section5_study("series", n=201)
