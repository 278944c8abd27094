"""The wheel-rail vertical peak force of a run: mean of the per-rotation maxima (paper Eq. (15)).

Reference: Ye, Shi, Poveda-Reyes & Hecht, J. Zhejiang Univ. Sci. A, Sec. 4.1, Eq. (15) and Fig. 9a: because the
peaks in successive wheel rotations differ (irregularities, non-linear suspension), Q is the mean of the peak force
A_i of each of the k wheel rotations.

Windowing used here (the paper does not state it): rotation i covers ``t0 + i*P <= t < t0 + (i+1)*P`` with ``t0 = t[0]``
and P the rotation period ``2 pi R / V``. Each sample stands for one sampling interval dt (the median spacing), so
the record covers ``t[-1] - t[0] + dt``. Only complete rotations count: an incomplete last rotation is DISCARDED,
because its maximum may miss the impact and would bias Q low. A record shorter than one rotation raises InputError.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..validation import positive
from ._checks import as_float_array


def rotation_period(wheel_radius: float, speed: float) -> float:
    """Wheel rotation period ``P = 2 pi R / V``, s (R rolling radius in m, V speed in m/s).

    Parameters
    ----------
    wheel_radius : float
        Rolling radius R [m].
    speed : float
        Vehicle speed V [m/s].

    Returns
    -------
    float
        Period P [s].
    """
    r = positive("wheel_radius (m)", wheel_radius)
    v = positive("speed (m/s)", speed)
    return 2.0 * math.pi * r / v


def rotation_peaks(t, force, period: float) -> np.ndarray:
    """Maximum of ``force`` in each complete wheel rotation (the A_i of Eq. (15)), in the force's unit.

    ``t`` (s) must be strictly increasing and as long as ``force``; see the module docstring for the windows.

    Parameters
    ----------
    t : array_like
        Sample times, strictly increasing [s].
    force : array_like
        Force samples, same length as ``t`` (any unit, e.g. N).
    period : float
        Wheel rotation period [s].

    Returns
    -------
    numpy.ndarray
        One peak per complete rotation, in the force's unit.
    """
    t = as_float_array("t (s)", t)
    f = as_float_array("force", force)
    p = positive("period (s)", period)
    if t.ndim != 1 or f.shape != t.shape:
        raise InputError(f"t and force must be 1-D and of equal length, got shapes {t.shape} and {f.shape}")
    if t.size < 2:
        raise InputError(f"need at least 2 samples, got {t.size}")
    dts = np.diff(t)
    if (dts <= 0).any():
        i = int(np.argmax(dts <= 0))
        raise InputError(f"t must be strictly increasing, but t[{i + 1}]={t[i + 1]!r} <= t[{i}]={t[i]!r}")
    dt = float(np.median(dts))
    covered = t[-1] - t[0] + dt
    k = int(math.floor((covered + 1e-6 * dt) / p))
    if k < 1:
        raise InputError(f"record of {covered:.6g} s is shorter than one wheel rotation ({p:.6g} s)")
    # index of the rotation each sample belongs to (rounding-safe at the window edges)
    idx = np.floor((t - t[0] + 1e-6 * dt) / p).astype(np.int64)
    keep = idx < k
    peaks = np.full(k, -np.inf)
    np.maximum.at(peaks, idx[keep], f[keep])
    if not np.isfinite(peaks).all():
        empty = int(np.argmax(~np.isfinite(peaks)))
        raise InputError(f"wheel rotation {empty} holds no sample; sampling interval is longer than the period")
    return peaks


def peak_average(t, force, period: float) -> float:
    """Wheel-rail vertical peak force ``Q = (A_1 + ... + A_k) / k`` over complete wheel rotations (paper Eq. (15)).

    Parameters
    ----------
    t : array
        Sample times, s, strictly increasing (uniform sampling expected).
    force : array
        Vertical wheel-rail force samples, N.
    period : float
        Wheel rotation period, s (:func:`rotation_period`).

    Returns
    -------
    float
        Mean of the per-rotation maxima, in the unit of ``force``. An incomplete last rotation is discarded.
    """
    return float(np.mean(rotation_peaks(t, force, period)))
