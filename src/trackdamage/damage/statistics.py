"""Record-independent statistics of a run: means over wheel revolutions with a 95 % confidence half-width.

A run's damage figures are means of per-revolution values x_1 ... x_k (the peak force of each revolution, its mean
wear number, its mean RCF damage, ...). Successive revolutions are correlated (the vehicle's lateral modes last
several revolutions), so the naive standard error s/sqrt(k) is too small. We use **non-overlapping batch means**
(Law & Kelton, *Simulation Modeling and Analysis*, 3rd ed. 2000, Sec. 9.5.3; Flegal & Jones, Ann. Statist. 38,
2010): the k values are cut into n_b batches of b consecutive revolutions, and the half-width of the 95 % interval
of the mean is

    h = t_{0.975, n_b - 1} * s_b / sqrt(n_b),       s_b = standard deviation of the batch means.

The batch length b comes from the series' own autocorrelation: b = ceil(2 tau), tau the integrated autocorrelation
time tau = 1 + 2 sum_{j=1}^{M} rho_j with Sokal's automatic window (the smallest M with M >= c tau(M), c = 5;
Sokal, *Monte Carlo methods in statistical mechanics*, Cargese lectures 1996, Sec. 3). For independent revolutions
tau = 1, b = 2. At least :data:`MIN_BATCHES` batches are required; a shorter series gives NaN (no honest interval),
never a made-up number. The last k mod b revolutions are not used for the interval (they are for the mean).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

#: Sokal's window constant c (M >= c tau)
SOKAL_C = 5.0
#: fewest batches for which a confidence interval is given
MIN_BATCHES = 4


def integrated_autocorrelation_time(x, c: float = SOKAL_C) -> float:
    """Integrated autocorrelation time tau = 1 + 2 sum rho_j of a stationary series (in samples; 1 if independent),
    with Sokal's automatic window M (smallest M >= c tau(M)). A constant series has tau = 1.

    Parameters
    ----------
    x : array_like
        Stationary 1-D series (any unit).
    c : float, optional
        Sokal's window constant [1].

    Returns
    -------
    float
        τ [samples].
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise InputError(f"need a 1-D series of at least 2 values, got shape {x.shape}")
    if not np.isfinite(x).all():
        raise InputError("series holds NaN or inf")
    d = x - x.mean()
    var = float(np.dot(d, d)) / x.size
    if var <= 1e-300 * max(1.0, float(np.max(np.abs(x))) ** 2):
        return 1.0
    n = x.size
    # autocovariance by FFT (biased estimator, Sokal's choice: it keeps the estimate positive definite)
    f = np.fft.rfft(d, 2 * n)
    acov = np.fft.irfft(f * np.conj(f))[:n] / n
    rho = acov / acov[0]
    tau = 1.0
    for m in range(1, n):
        tau += 2.0 * rho[m]
        if m >= c * tau:
            break
    return max(tau, 1.0)


def batch_length(x) -> int:
    """Batch length b = ceil(2 tau) revolutions (module docstring), at least 1.

    Parameters
    ----------
    x : array_like
        Per-revolution series (any unit).

    Returns
    -------
    int
        Batch length [revolutions].
    """
    return max(1, int(math.ceil(2.0 * integrated_autocorrelation_time(x))))


def mean_ci95(x, batch: int | None = None) -> tuple[float, float, int, int]:
    """Mean of the per-revolution series ``x`` and its 95 % confidence half-width by batch means.

    Returns ``(mean, half_width, batch_length, n_batches)``; ``half_width`` is NaN when fewer than
    :data:`MIN_BATCHES` batches fit. ``batch`` overrides the autocorrelation-based batch length.

    Parameters
    ----------
    x : array_like
        Per-revolution series (any unit).
    batch : int, optional
        Batch length [revolutions]; default from the autocorrelation time.

    Returns
    -------
    tuple
        Mean and half-width (unit of ``x``), batch length and number of batches.
    """
    from scipy.stats import t as student_t

    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 1:
        raise InputError(f"need a 1-D series of at least 1 value, got shape {x.shape}")
    mean = float(np.mean(x))
    if x.size < 2:
        return mean, math.nan, 1, 1
    b = batch_length(x) if batch is None else int(batch)
    if b < 1:
        raise InputError(f"batch length must be >= 1, got {batch!r}")
    nb = x.size // b
    if nb < MIN_BATCHES:
        return mean, math.nan, b, nb
    means = x[: nb * b].reshape(nb, b).mean(axis=1)
    s = float(np.std(means, ddof=1))
    return mean, float(student_t.ppf(0.975, nb - 1) * s / math.sqrt(nb)), b, nb


def rotation_values(t, x, period: float, reducer: str = "mean") -> np.ndarray:
    """Per-revolution ``reducer`` ("mean", "max" or "median") of ``x`` over complete wheel revolutions, with the
    windows of :func:`trackdamage.damage.peaks.rotation_peaks` (an incomplete last revolution is discarded).

    Parameters
    ----------
    t, period : array_like, float
        As in :func:`trackdamage.damage.peaks.rotation_peaks` (units there).
    x : array_like
        Samples, same length as ``t`` (any unit).
    reducer : str, optional
        ``"mean"``, ``"max"`` or ``"median"``.

    Returns
    -------
    numpy.ndarray
        One value per complete revolution, unit of ``x``.
    """
    from .peaks import rotation_peaks

    x = np.asarray(x, dtype=float)
    if reducer == "max":
        return rotation_peaks(t, x, period)
    t = np.asarray(t, dtype=float)
    k = rotation_peaks(t, np.zeros_like(x), period).size  # validates t and gives the number of revolutions
    dt = float(np.median(np.diff(t)))
    idx = np.floor((t - t[0] + 1e-6 * dt) / period).astype(np.int64)
    keep = idx < k
    if reducer == "mean":
        sums = np.bincount(idx[keep], weights=x[keep], minlength=k)
        return sums / np.bincount(idx[keep], minlength=k)
    if reducer == "median":
        order = np.argsort(idx[keep], kind="stable")
        xs, ids = x[keep][order], idx[keep][order]
        cuts = np.searchsorted(ids, np.arange(1, k))
        return np.array([np.median(part) for part in np.split(xs, cuts)])
    raise InputError(f"reducer must be 'mean', 'max' or 'median', got {reducer!r}")


__all__ = ["integrated_autocorrelation_time", "batch_length", "mean_ci95", "rotation_values", "MIN_BATCHES"]
