"""State-space realizations the vehicles and the numerics share: one input to several
outputs in controllable form (:func:`simo_statespace`), a product of sections in cascade
(:func:`cascade`), and a realization with ISO 2631-1 weightings appended to its outputs
(:func:`weighted_realization`)."""

import numpy as np
import scipy.linalg

from .comfort import weighting_sections

__all__ = ["simo_statespace", "cascade", "weighted_realization"]


def simo_statespace(den, nums):
    """Minimal-form realization (A, B, C, D) of one input to several outputs.

    Controllable canonical form over the common denominator, then diagonal
    balancing (an exact similarity transform by powers of two). It is minimal
    when no root of `den` is a root of every numerator.

    Parameters
    ----------
    den : array_like
        1-D denominator coefficients, highest power first.
    nums : array_like
        2-D, one numerator per row, degree <= that of `den`.

    Returns
    -------
    A, B, C, D : ndarray
    """
    den = np.trim_zeros(np.asarray(den, dtype=float), "f")
    nums = np.asarray(nums, dtype=float)
    nums = nums.reshape(-1, nums.shape[-1])
    n = den.size - 1
    if nums.shape[1] > n + 1:
        extra = nums[:, : nums.shape[1] - n - 1]
        if np.any(extra != 0):
            raise ValueError("a numerator has a higher degree than the denominator (improper)")
        nums = nums[:, nums.shape[1] - n - 1:]
    nums = np.concatenate([np.zeros((nums.shape[0], n + 1 - nums.shape[1])), nums], axis=1) / den[0]
    p = den / den[0]
    D = nums[:, :1].copy()
    C = nums[:, 1:] - D * p[1:]
    A = np.zeros((n, n))
    A[0, :] = -p[1:]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    if n > 1:
        A, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
        B = B / scale[:, None]
        C = C * scale[None, :]
    return A, B, C, D


def cascade(sections):
    """A realization of the product of SISO sections (num, den), each realized on its own
    and connected in series: well conditioned where the product's companion form is not."""
    A = B = C = D = None
    for num, den in sections:
        a, b, c, d = simo_statespace(den, [num])
        if A is None:
            A, B, C, D = a, b, c, d
            continue
        n, m = A.shape[0], a.shape[0]
        A = np.block([[A, np.zeros((n, m))], [b @ C, a]])
        B = np.concatenate([B, b @ D])
        C = np.concatenate([d @ C, c], axis=1)
        D = d @ D
    return A, B, C, D


def weighted_realization(A, B, Cs, names):
    """The realization with each output's ISO 2631-1 weighting appended: one filter copy per
    weighted output and delay, driven by that delay's output row (W acts on each delayed
    part alike: W * Σ_j y_j(t - τ_j) = Σ_j (W * y_j)(t - τ_j))."""
    rows = [c.copy() for c in Cs]
    n = A.shape[0]
    extra = []
    for i, name in enumerate(names):
        if name is None:
            continue
        Aw, Bw, Cw, Dw = cascade(weighting_sections(name))
        for j, C in enumerate(Cs):
            extra.append((i, j, Aw, Bw @ C[i:i + 1], Cw, Dw))
    size = n + sum(e[2].shape[0] for e in extra)
    Az = np.zeros((size, size))
    Az[:n, :n] = A
    Bz = np.concatenate([B, np.zeros((size - n, B.shape[1]))])
    out = [np.concatenate([c, np.zeros((c.shape[0], size - n))], axis=1) for c in rows]
    at = n
    for i, j, Aw, drive, Cw, Dw in extra:
        r = Aw.shape[0]
        Az[at:at + r, at:at + r] = Aw
        Az[at:at + r, :n] = drive
        # the weighted row of delay j: the filter's output (plus its feedthrough); the other
        # delays' rows of this output carry their own copies
        out[j][i, :n] = Dw[0, 0] * Cs[j][i]
        out[j][i, at:at + r] = Cw[0]
        at += r
    return Az, Bz, out
