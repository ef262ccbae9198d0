"""The paper's section 5: the (e, p) sweeps and its statements, checked on the exact model."""

import numpy as np

from ..app.sweeps import sweep
from ..numerics.h2 import h2_rms
from ..optimization.objective import UnifiedObjective
from ..paper_data import PAPER_BOUNDS, PAPER_DESIGNS

__all__ = ["section5_study", "section5_findings", "CHANGE_RTOL"]

#: A change along b counts (a rise, a fall) only beyond this fraction of the value: the
#: exact H2 values are good to about 1e-11 relative, so anything larger is the model's.
CHANGE_RTOL = 1e-9


def section5_study(layout, n=201, *, store=None, client=None, progress=False):
    """The paper's section 5 sweep: e in [0, 0.1] m x p in [0.005, 0.03] m, c of Table 2 or 3.

    Parameters
    ----------
    layout : {"series", "parallel"}
    n : int
        Grid points along each of e and p (the paper: 201).
    store, client, progress
        As for :func:`isd_control.sweep`.

    Returns
    -------
    SweepResult
        With ``b`` (Figure 10) and the three RMS surfaces (Figures 11-16).

    Examples
    --------
    >>> res = section5_study("series", n=11)
    >>> res.shape, round(float(res["b"].max()))                 # b at e = 0.1, p = 0.005 [kg]
    ((11, 11), 9475)
    """
    lb, ub = PAPER_BOUNDS
    return sweep(layout, {"c": PAPER_DESIGNS[layout]["c"]}, e=np.linspace(lb[0], ub[0], n),
                 p=np.linspace(lb[2], ub[2], n), store=store, client=client, progress=progress)


def section5_findings():
    """The paper's section 5 statements, checked on the exact model.

    Each statement is checked along b (only b matters at fixed c) over the
    inertances reachable in the paper's bounds, and on the (e, p) sweeps.

    Returns
    -------
    list of dict
        ``statement``, ``agrees`` (bool) and ``detail`` (what the model gives).

    Examples
    --------
    >>> [f["agrees"] for f in section5_findings()]
    [True, True, False, True, True, False]
    """
    b_lo, b_hi = UnifiedObjective("series").b_range
    b = np.geomspace(b_lo, b_hi, 400)
    out = []
    r = h2_rms("series", {"b": b, "c": PAPER_DESIGNS["series"]["c"]}).as_array()
    b_min = b[np.argmin(r[:, 0])]
    out.append({"statement": "series: RMS body acceleration is lowest for b in [200, 1000] kg",
                "agrees": bool(200 <= b_min <= 1000),
                "detail": f"minimum at b = {b_min:.0f} kg (c = {PAPER_DESIGNS['series']['c']:g} N s/m)"})
    for i, name in ((1, "working space"), (2, "tire load")):
        y = r[:, i]
        rise = np.diff(y) / y[:-1]                            # relative change per step
        falls = bool(np.all(rise < CHANGE_RTOL))
        k = int(np.argmin(y))
        out.append({"statement": f"series: RMS {name} falls as b grows",
                    "agrees": falls,
                    "detail": ("falls over the whole range" if falls else
                               f"falls up to b = {b[k]:.0f} kg, then rises by "
                               f"{y[-1] / y[k] - 1:.1e} relative ({y[k]:.6g} -> {y[-1]:.6g}; "
                               f"a change counts beyond {CHANGE_RTOL:g}, the values being "
                               "exact to about 1e-11)")
                              + f", b in [{b_lo:.1f}, {b_hi:.0f}] kg"})
    rp = h2_rms("parallel", {"b": b, "c": PAPER_DESIGNS["parallel"]["c"]}).as_array()
    for i, name in ((0, "body acceleration"), (2, "tire load")):
        out.append({"statement": f"parallel: RMS {name} grows with b",
                    "agrees": bool(np.all(np.diff(rp[:, i]) > CHANGE_RTOL * rp[:-1, i])),
                    "detail": f"{rp[0, i]:.4g} at b = {b_lo:.1f} kg to {rp[-1, i]:.4g} at "
                              f"b = {b_hi:.0f} kg"})
    d = np.diff(rp[:, 1]) / rp[:-1, 1]
    out.append({"statement": "parallel: RMS working space declines as b grows, range below 0.01 m",
                "agrees": bool(np.all(d < -CHANGE_RTOL) and rp[:, 1].max() < 0.01),
                "detail": f"{'grows' if np.all(d > CHANGE_RTOL) else 'varies'} from {rp[0, 1]:.5f} to "
                          f"{rp[-1, 1]:.5f} m (below 0.01 m: {bool(rp[:, 1].max() < 0.01)})"})
    return out
