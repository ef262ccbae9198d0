"""The fast route's batch pipeline, stage by stage.

A batch of designs goes through these stages, each taking and returning arrays:

1. :func:`evaluate_chunk`: a chunk on the compiled batch evaluator
   (:mod:`isd_control.numerics._compiled`) where it applies, else the general route
   (:func:`isd_control.numerics.recursion.variances_checked` on the model polynomials): the
   variances, which entries float64 cannot vouch for (``suspect``) and which need the
   rounding check (``check``);
2. :func:`sort_out`: the rounding check of the cancelling entries (a few one by one on the
   compiled one-design evaluator, more in one stacked pass), which adds to the suspects;
3. :func:`vouched`: the suspects rerun together in :data:`WIDE_FLOAT` with the same checks
   (:func:`wide_recheck`), and what that cannot vouch for on the exact route
   (:func:`isd_control.numerics.exact.exact_fallback`), design by design.

:func:`batch_variances` runs them chunk by chunk; :func:`one_design` is the same for one
design of floats.
"""

import numpy as np

from ..models.quarter_car import OUTPUTS
from ._compiled import evaluator, workspace
from .exact import exact_fallback
from .recursion import (COND_SAFE, ERROR_TOL, MARGIN_TOL, SIGNS, bump_factors, core, moved, recheck,
                        triage, variances_checked)

__all__ = ["CHUNK", "FEW", "SMALL", "WIDE_FLOAT", "LEAN_SAFE", "wide_recheck", "lean_scalar",
           "vouched", "one_design", "compiled_chunk", "recheck_compiled", "evaluate_chunk",
           "sort_out", "batch_variances"]


#: Designs per chunk of a batch: the compiled evaluator's workspace rows (~30 of them for the
#: paper's layouts) then hold about 7 MB per thread; measured as fast as larger chunks at 10^4
#: and 10^5 designs and faster at 10^6 (benchmarks/run.py).
CHUNK = 1 << 15


#: A float wider than float64 where numpy has one (x86's 80-bit long double: 64-bit
#: significand), else None: designs float64 cannot vouch for are first rerun in it.
WIDE_FLOAT = np.longdouble if np.finfo(np.longdouble).eps < 1e-18 else None


def wide_recheck(car, values, road, weighting):
    """Designs float64 cannot vouch for, rerun in :data:`WIDE_FLOAT` with the same checks.

    `values`: a batch (float64 arrays, one entry per design). The model and the recursion
    are those of the general route in the wider float; a value is accepted where its
    pivots are decided at that precision (:data:`MARGIN_TOL` scaled by the ratio of the
    two epsilons), it is finite, and the rounding check at that precision (8 of its ulp)
    moves it by no more than :data:`ERROR_TOL`. Returns the variances (3, m) as float64
    and which of them are accepted; the others take the exact route.
    """
    m = len(next(iter(values.values())))
    wide = {k: np.asarray(v, dtype=WIDE_FLOAT) for k, v in values.items()}
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        den, nums = car.polynomials(wide, road, weighting=weighting)
        out, stable, margin = core(den, nums)
        out = [np.broadcast_to(o, (m,)) for o in out]
        var = np.stack(out).astype(float)
        tol = MARGIN_TOL * (float(np.finfo(WIDE_FLOAT).eps) / float(np.finfo(float).eps))
        ok = (np.broadcast_to(stable, (m,)) & (np.broadcast_to(margin, (m,)) >= tol)
              & np.all(np.isfinite(var), axis=0))
        if ok.any():
            at = (np.flatnonzero(ok),)
            ok[at] = ~recheck(den, nums, out, at, (m,), dtype=WIDE_FLOAT)
    return var, ok


#: Up to this many cancelling designs in a chunk are re-checked one by one (compiled);
#: more are re-checked together in one stacked pass.
FEW = 16


#: Batches up to this size are evaluated design by design (compiled float code): below it,
#: numpy's fixed cost per operation outweighs the work (benchmarks/run.py, batch of 100).
SMALL = 32


#: A stable design whose smallest pivot over its scale is at least this needs no check.
LEAN_SAFE = max(MARGIN_TOL, 1.0 / COND_SAFE)


def lean_scalar(car, values, road, weighting=None):
    """The variances of one design on the car's compiled evaluator, where it applies and
    float64 vouches for them (else None: the general route decides)."""
    if not road.pole > 0.0:
        return None
    names, f = evaluator(car, weighting=weighting)
    args = [values[k] for k in names]
    if 0.0 in args:                       # a zero element changes the structure
        return None
    got = f(*args, road.pole, road.noise_gain)
    if got is None:                        # outside the common case (an unstable design, ...)
        return None
    var, margin = got
    if not margin >= MARGIN_TOL:           # sign of a pivot not decided in float64
        return None
    if margin < 1.0 / COND_SAFE:           # cancelling pivots: the rounding check, compiled
        bumped = evaluator(car, weighting=weighting, bumped=True)[1]
        for fb in bump_factors(f.n_coefficients):
            alt = bumped(*args, road.pole, road.noise_gain, fb)
            if alt is None:
                return None
            for v, w in zip(var, alt[0]):
                if not (w == v or (v != 0.0 and abs(w / v - 1.0) <= ERROR_TOL)):
                    return None
    return var


def vouched(car, fixed, varying, road, weighting):
    """Variances (3, m) of designs float64 cannot vouch for: the wider float where it can
    (:func:`wide_recheck`), else the exact route, design by design."""
    m = len(next(iter(varying.values()))) if varying else 1
    if m == 0:
        return np.empty((len(OUTPUTS), 0))
    var = np.empty((len(OUTPUTS), m))
    todo = np.arange(m)
    if WIDE_FLOAT is not None:
        batch = {k: np.broadcast_to(x, (m,)) for k, x in fixed.items()}
        batch.update(varying)
        var, ok = wide_recheck(car, batch, road, weighting)
        todo = todo[~ok]
    for j in todo:
        one = dict(fixed)
        one.update({k: float(v[j]) for k, v in varying.items()})
        var[:, j] = exact_fallback(car, one, road, weighting)
    return var


def one_design(car, values, road, weighting):
    """The fast method's variances of one design (floats): compiled where it applies, else
    the general route, each value vouched for (the wider float, then the exact route)."""
    var = lean_scalar(car, values, road, weighting)
    if var is not None:
        return var
    den, nums = car.polynomials(values, road, weighting=weighting)
    var, suspect = variances_checked(den, nums)
    if suspect:
        var = [float(x) for x in vouched(car, values, {}, road, weighting)[:, 0]]
    return var


def compiled_chunk(car, fixed, varying, road, weighting):
    """A chunk of designs on the car's compiled batch evaluator.

    `fixed`: the values common to the chunk (floats); `varying`: the others (arrays of
    the chunk's length). Returns the variances (3, n), whether an entry's pivots are
    undecided and whether it needs the rounding check; None where the evaluator does not
    apply (a zero value, no low-cut road pole, an entry outside the common case).
    """
    if not varying or not road.pole > 0.0 or 0.0 in fixed.values():
        return None
    for v in varying.values():
        if not v.all():                        # a zero element changes the structure
            return None
    names, f = evaluator(car, varying, weighting=weighting)
    n = len(next(iter(varying.values())))
    out, margin = np.empty((len(OUTPUTS), n)), np.empty(n)
    args = [varying[k] if k in varying else fixed[k] for k in names]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        if f(*args, road.pole, road.noise_gain, out, margin, workspace(f.n_rows, n)) is None:
            return None
    near, check = triage(True, margin)
    return out, near, check


def recheck_compiled(car, fixed, varying, idx, out, road, weighting):
    """The rounding check of the entries `idx` on the compiled evaluator with perturbed
    coefficients (the same reruns as moved, stacked); None where it does not apply."""
    n_pat = SIGNS.shape[0]
    block = max(1, CHUNK // n_pat)              # stacked reruns no longer than a chunk
    if idx.size > block:
        parts = [recheck_compiled(car, fixed, varying, idx[i:i + block], out, road, weighting)
                 for i in range(0, idx.size, block)]
        return None if any(p is None for p in parts) else np.concatenate(parts)
    names, f = evaluator(car, varying, weighting=weighting, bumped=True)
    m = idx.size
    args = [np.tile(varying[k][idx], n_pat) if k in varying else fixed[k] for k in names]
    fb = np.repeat(np.array(bump_factors(f.n_coefficients)).T, m, axis=1)   # (coeffs, n_pat m)
    alt, margin = np.empty((len(OUTPUTS), n_pat * m)), np.empty(n_pat * m)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        if f(*args, road.pole, road.noise_gain, alt, margin, workspace(f.n_rows, n_pat * m),
             fb) is None:
            return None
        ref = out[:, idx][:, None, :]
        got = alt.reshape(len(OUTPUTS), n_pat, m)
        rel = np.where(np.isinf(ref) & np.isinf(got), 0.0, np.abs(got / ref - 1.0))
    return np.any(~(rel <= ERROR_TOL), axis=(0, 1))


def evaluate_chunk(car, fixed, chunk, block, road, weighting):
    """Stage 1: a chunk's variances, written into `block`.

    Parameters
    ----------
    car : QuarterCar
    fixed : dict
        Values common to the batch (floats).
    chunk : dict
        The varying values over the chunk (arrays of its length n).
    block : ndarray, shape (K, n)
        Receives the variances.
    road : RoadModel
    weighting : str or None

    Returns
    -------
    suspect : ndarray of bool, shape (n,)
        Entries float64 cannot vouch for (undecided or unstable pivots).
    check : ndarray of int
        Indices of the entries whose pivots cancel: the rounding check's.
    polys : tuple or None
        (den, nums, variances) of the general route, where it ran (the rounding check
        reuses them); None after the compiled evaluator.
    """
    n = block.shape[1]
    done = compiled_chunk(car, fixed, chunk, road, weighting)
    if done is None:
        full = {k: np.broadcast_to(x, (n,)) for k, x in fixed.items()}
        full.update(chunk)
        den, nums = car.polynomials(full, road, weighting=weighting)
        out, suspect, check = variances_checked(den, nums, defer=True)
        polys = (den, nums, out)
    else:
        out, suspect, check = done
        polys = None
    for i, v in enumerate(out):
        block[i] = v
    return (np.array(np.broadcast_to(suspect, (n,))), np.flatnonzero(np.broadcast_to(check, (n,))),
            polys)


def sort_out(car, fixed, chunk, block, suspect, check, polys, road, weighting, design):
    """Stage 2: the rounding check of the cancelling entries `check`; where it moves a value
    beyond :data:`ERROR_TOL` the entry joins `suspect` (updated in place, and returned).

    A few entries (up to :data:`FEW`) are rechecked one by one on the compiled one-design
    evaluator (their values rewritten in `block` where it vouches for them); more in one
    stacked pass, compiled where it applies, else on the chunk's polynomials. `design(j)`:
    the chunk's entry j as a dict of floats.
    """
    n = block.shape[1]
    if 0 < check.size <= FEW and road.pole > 0.0:
        for j in check:
            lean = lean_scalar(car, design(j), road, weighting)
            if lean is None:
                suspect[j] = True
            else:
                block[:, j] = lean
    elif check.size:
        if polys is not None:                      # the chunk's polynomials are at hand
            den, nums, out = polys
            changed = recheck(den, nums, out, (check,), (n,))
        else:
            changed = recheck_compiled(car, fixed, chunk, check, block, road, weighting)
        if changed is None:                        # the compiled reruns left the common case
            sub = {k: np.broadcast_to(x, (check.size,)) for k, x in fixed.items()}
            sub.update({k: v[check] for k, v in chunk.items()})
            den, nums = car.polynomials(sub, road, weighting=weighting)
            changed = moved(den, nums, [v[check] for v in block])
        suspect[check] = changed
    return suspect


def batch_variances(car, fixed, varying, size, road, weighting):
    """The fast route's variances (K, size) of a batch, chunk by chunk through the stages
    (:func:`evaluate_chunk`, :func:`sort_out`, :func:`vouched`).

    Parameters
    ----------
    car : QuarterCar
    fixed : dict
        Values common to the batch (floats).
    varying : dict
        The others, flat arrays of length `size`.
    size : int
    road : RoadModel
    weighting : str or None

    Returns
    -------
    ndarray, shape (len(OUTPUTS), size)
    """
    var = np.empty((len(OUTPUTS), size))
    for start in range(0, size, CHUNK):
        stop = min(start + CHUNK, size)
        chunk = {k: v[start:stop] for k, v in varying.items()}
        block = var[:, start:stop]

        def design(j, start=start):
            one = dict(fixed)
            one.update({k: float(v[start + j]) for k, v in varying.items()})
            return one

        suspect, check, polys = evaluate_chunk(car, fixed, chunk, block, road, weighting)
        suspect = sort_out(car, fixed, chunk, block, suspect, check, polys, road, weighting,
                           design)
        bad = np.flatnonzero(suspect)
        block[:, bad] = vouched(car, fixed, {k: v[bad] for k, v in chunk.items()}, road,
                                weighting)
    return var
