"""Kalker's creepage and spin coefficients C11, C22, C23, C33 of the linear theory of rolling contact.

Sources
-------
* C11, C22, C23: J.J. Kalker, *Three-dimensional elastic bodies in rolling contact*, Kluwer 1990, Table E.3, as
  encoded in CONTACT ``m_hertz.f90`` subroutine ``linrol`` (E.A.H. Vollebregt, Apache-2.0), with CONTACT's
  interpolation: linear in g between table rows (g = a/b for a <= b, g = b/a for a > b, rows g = 0.1 ... 1.0),
  then quadratic Lagrange interpolation of the **reciprocals** 1/C through ν = 0, 0.25, 0.5; for g < 0.101 the
  asymptotic expressions of Kalker (1990) App. E as in ``linrol``.
* C33 (spin moment): Kalker's table (same g rows, ν = 0 / 0.25 / 0.5) as transcribed in the public code
  ``wangjianbin123/OpenVSD`` (``WRcontForce.cpp``, ``kalker1_c33``).  It is a single secondary source: it could not
  be checked against Kalker's book here.  We interpolate it the same way as CONTACT interpolates C11–C23.  No
  asymptote for C33 was found, so outside the table (g < 0.1) :func:`kalker_c33` returns NaN rather than guess.

a is the semi-axis in the rolling direction, b the lateral one.  The coefficients are dimensionless.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..validation import positive

__all__ = ["kalker_coefficients", "kalker_c33", "KALKER_G_ROWS", "KALKER_NU_NODES"]

KALKER_G_ROWS = np.round(np.arange(1, 11) * 0.1, 10)
KALKER_NU_NODES = (0.0, 0.25, 0.5)

# _TABLE[case][row, coef, nu]: case 0 = a <= b (g = a/b), case 1 = a > b (g = b/a); coef = C11, C22, C23
_TABLE = np.array([
    [[[2.51, 3.31, 4.85], [2.51, 2.52, 2.53], [.334, .473, .731]],
     [[2.59, 3.37, 4.81], [2.59, 2.63, 2.66], [.483, .603, .809]],
     [[2.68, 3.44, 4.80], [2.68, 2.75, 2.81], [.607, .715, .889]],
     [[2.78, 3.53, 4.82], [2.78, 2.88, 2.98], [.720, .823, .977]],
     [[2.88, 3.62, 4.83], [2.88, 3.01, 3.14], [.827, .929, 1.07]],
     [[2.98, 3.72, 4.91], [2.98, 3.14, 3.31], [.930, 1.03, 1.18]],
     [[3.09, 3.81, 4.97], [3.09, 3.28, 3.48], [1.03, 1.14, 1.29]],
     [[3.19, 3.91, 5.05], [3.19, 3.41, 3.65], [1.13, 1.25, 1.40]],
     [[3.29, 4.01, 5.12], [3.29, 3.54, 3.82], [1.23, 1.36, 1.51]],
     [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63]]],
    [[[10.7, 11.7, 12.9], [10.7, 12.8, 16.0], [12.2, 14.6, 18.0]],
     [[6.96, 7.78, 8.82], [6.96, 8.14, 9.79], [5.72, 6.63, 7.89]],
     [[5.57, 6.34, 7.34], [5.57, 6.40, 7.51], [3.79, 4.32, 5.01]],
     [[4.84, 5.57, 6.57], [4.84, 5.48, 6.31], [2.88, 3.24, 3.70]],
     [[4.37, 5.10, 6.11], [4.37, 4.90, 5.56], [2.35, 2.62, 2.96]],
     [[4.06, 4.78, 5.80], [4.06, 4.50, 5.04], [2.01, 2.23, 2.50]],
     [[3.82, 4.54, 5.58], [3.82, 4.21, 4.67], [1.76, 1.95, 2.18]],
     [[3.65, 4.36, 5.42], [3.65, 3.99, 4.39], [1.58, 1.75, 1.94]],
     [[3.51, 4.22, 5.30], [3.51, 3.81, 4.16], [1.44, 1.59, 1.77]],
     [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63]]],
])

# C33[case][row, nu]
_C33 = np.array([
    [[6.42, 8.28, 11.7], [3.46, 4.27, 5.66], [2.49, 2.96, 3.72], [2.02, 2.32, 2.77], [1.74, 1.93, 2.22],
     [1.56, 1.68, 1.86], [1.43, 1.50, 1.60], [1.34, 1.37, 1.42], [1.27, 1.27, 1.27], [1.21, 1.19, 1.16]],
    [[0.795, 0.526, 0.228], [0.828, 0.601, 0.341], [0.868, 0.674, 0.446], [0.912, 0.747, 0.549],
     [0.958, 0.819, 0.650], [1.01, 0.892, 0.751], [1.05, 0.965, 0.852], [1.10, 1.04, 0.954],
     [1.16, 1.11, 1.06], [1.21, 1.19, 1.16]],
])


def _case_g(a_over_b: float) -> tuple[int, float]:
    r = positive("a/b", a_over_b)
    return (0, r) if r <= 1.0 else (1, 1.0 / r)


def _check_nu(nu: float) -> float:
    nu = float(nu)
    if not math.isfinite(nu) or not 0.0 <= nu <= 0.5:
        raise InputError(f"Poisson ratio nu must be in [0, 0.5], got {nu!r}")
    return nu


def _interp_table(rows: np.ndarray, g: float, nu: float) -> np.ndarray:
    """Linear in g between rows (rows[i] at g = 0.1 (i+1)), then Lagrange in ν of the reciprocals (CONTACT linrol)."""
    irow = int(10.0 * g - 0.005)  # 1-based row of the lower node, as in linrol
    irow = min(max(irow, 1), 9)
    fac = 10.0 * g - irow
    c = fac * rows[irow] + (1.0 - fac) * rows[irow - 1]  # (..., 3 nu)
    inv = ((nu - 0.25) * (nu - 0.5) * 8.0 / c[..., 0]
           - (nu - 0.5) * nu * 16.0 / c[..., 1]
           + nu * (nu - 0.25) * 8.0 / c[..., 2])
    return 1.0 / inv


def kalker_coefficients(a_over_b: float, nu: float) -> tuple[float, float, float]:
    """(C11, C22, C23) for ellipticity a/b (a rolling, b lateral) and Poisson ratio ν (Kalker 1990 Table E.3).

    Interpolation and asymptotes exactly as CONTACT ``linrol`` (module docstring).

    Parameters
    ----------
    a_over_b : float
        Ellipticity a/b of the contact ellipse [1] (a rolling, b lateral semi-axis).
    nu : float
        Poisson's ratio [1].

    Returns
    -------
    tuple of float
        C11, C22, C23 [1] (dimensionless creep coefficients).
    """
    case, g = _case_g(a_over_b)
    nu = _check_nu(nu)
    pi = math.pi
    if g < 0.101:
        if case == 0:
            c11 = pi**2 / 4.0 / (1.0 - nu)
            c22 = pi**2 / 4.0
            c23 = pi * math.sqrt(g) / 3.0 / (1.0 - nu) * (1.0 + nu * (math.log(16.0 / g) - 5.0))
        else:
            lam = math.log(16.0 / g**2)
            c11 = 2.0 * pi / (lam - 2.0 * nu) / g * (1.0 + (3.0 - math.log(4.0)) / (lam - 2.0 * nu))
            c22 = (2.0 * pi / g * (1.0 + (1.0 - nu) * (3.0 - math.log(4.0)) / ((1.0 - nu) * lam + 2.0 * nu))
                   / ((1.0 - nu) * lam + 2.0 * nu))
            c23 = 2.0 * pi / 3.0 / g**1.5 / ((1.0 - nu) * lam - 2.0 + 4.0 * nu)
        return c11, c22, c23
    c = _interp_table(_TABLE[case], g, nu)
    return float(c[0]), float(c[1]), float(c[2])


def kalker_c33(a_over_b: float, nu: float) -> float:
    """Spin-moment coefficient C33 (Kalker's table via OpenVSD, see module docstring); NaN for g < 0.1.

    Parameters
    ----------
    a_over_b : float
        Ellipticity a/b of the contact ellipse [1].
    nu : float
        Poisson's ratio [1].

    Returns
    -------
    float
        C33 [1], NaN below g = 0.1.
    """
    case, g = _case_g(a_over_b)
    nu = _check_nu(nu)
    if g < 0.1 - 1e-12:
        return float("nan")
    return float(_interp_table(_C33[case][:, None, :], max(g, 0.1), nu)[0])
