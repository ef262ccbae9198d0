"""What a Monte Carlo z-score means: its two-sided probability under the estimate's own law.

A Monte Carlo RMS of ``n`` independent replicates has a standard error estimated from
their spread, so ``z = (estimate - exact) / standard error`` follows Student's t with
``n - 1`` degrees of freedom (approximately: the delta method for the square root),
not the normal law: with 20 replicates a |z| of 3.2 has probability 0.005, not 0.001.
The outputs of one simulation share one road, so their z-scores are correlated and move
together: three large z of one sign are one unlucky road, not three.
"""

import numpy as np

__all__ = ["two_sided_p", "Z_NOTE"]

#: The sentence every Monte Carlo read-out prints beside its z-scores.
Z_NOTE = ("p: the two-sided probability of a |z| at least this large if the simulation is "
          "unbiased (Student's t with replicates - 1 degrees of freedom); the outputs share "
          "one road, so their z move together")


def two_sided_p(z, n_replicates):
    """Two-sided probability of a deviation at least ``|z|`` standard errors.

    Parameters
    ----------
    z : float or array_like
        z-scores (estimate - reference) / standard error.
    n_replicates : int
        Replicates behind each standard error (>= 2).

    Returns
    -------
    float or numpy.ndarray
        ``2 P(T > |z|)`` for T ~ t(n_replicates - 1), in [0, 1]; 1 at z = 0.

    Examples
    --------
    >>> round(float(two_sided_p(1.96, 10**6)), 3)       # the normal law's 5 %
    0.05
    >>> round(float(two_sided_p(-3.22, 20)), 4)
    0.0045
    """
    from scipy.stats import t
    p = 2.0 * t.sf(np.abs(np.asarray(z, dtype=float)), int(n_replicates) - 1)
    return float(p) if np.ndim(p) == 0 else p
