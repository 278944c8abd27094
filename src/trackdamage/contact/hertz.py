"""Hertz normal contact of two elastic bodies with elliptical contact area (identical materials).

Source: K.L. Johnson, *Contact Mechanics*, Cambridge University Press 1985, §4.2 (undeformed gap
h = A x² + B y²), and the equivalent formulation of CONTACT ``m_hertz.f90`` subroutine ``hzcalc3d``
(E.A.H. Vollebregt; J.J. Kalker, *Three-dimensional elastic bodies in rolling contact*, 1990, App. E).

With a >= b the semi-axes, e² = 1 - (b/a)² and K(e), E(e) the complete elliptic integrals, the Hertz solution for a
load N and combined modulus E* (1/E* = 2 (1 - ν²)/E for identical bodies) satisfies

    A_major / A_minor ratio:  B'/A' = [(a/b)² E(e) - K(e)] / [K(e) - E(e)]            (A' the smaller curvature)
    a³ = 3 N (K(e) - E(e)) / (2π E* e² A')          p0 = 3 N / (2π a b)          δ = p0 b K(e) / E*

where A' (the smaller combined curvature) goes with the major semi-axis a.  We solve the first relation for e with
``scipy.optimize.brentq`` on m = e² using ``scipy.special.ellipk``/``ellipe`` (which take the parameter m = e²).
The Hertz constant C_H = N / δ^1.5 does not depend on N.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

from ..errors import InputError
from ..validation import finite, positive

__all__ = ["HertzContact", "hertz_contact", "hertz_constant", "hertz_load", "combined_modulus", "shear_modulus"]


@dataclass(frozen=True)
class HertzContact:
    """Solution of the Hertz problem: semi-axes ``a`` (rolling, x) and ``b`` (lateral, y) [m], approach ``delta`` [m],
    Hertz constant ``C_H`` = N/δ^1.5 [N/m^1.5], maximum pressure ``p0`` [Pa], load ``N`` [N], ``e2`` = e²."""

    a: float
    b: float
    delta: float
    C_H: float
    p0: float
    N: float
    e2: float


def shear_modulus(E: float, nu: float) -> float:
    """G = E / (2 (1 + ν)) [Pa].

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [1], in [0, 0.5).

    Returns
    -------
    float
        G [Pa].
    """
    E = positive("E", E)
    nu = _poisson(nu)
    return E / (2.0 * (1.0 + nu))


def combined_modulus(E: float, nu: float) -> float:
    """E* for two bodies of the same material: 1/E* = 2 (1 - ν²)/E (Johnson 1985 §4.2 notation; equals G/(1-ν) as in CONTACT hzsol).

    Parameters
    ----------
    E : float
        Young's modulus of both bodies [Pa].
    nu : float
        Poisson's ratio [1], in [0, 0.5).

    Returns
    -------
    float
        E* [Pa].
    """
    E = positive("E", E)
    nu = _poisson(nu)
    return E / (2.0 * (1.0 - nu * nu))


def _poisson(nu: float) -> float:
    nu = finite("nu", nu)
    if not 0.0 <= nu < 0.5:
        raise InputError(f"Poisson ratio nu must be in [0, 0.5), got {nu!r}")
    return nu


def _curvature_ratio(m: float) -> float:
    """B'/A' (larger over smaller curvature) for eccentricity² m (Johnson §4.2)."""
    k, e = ellipk(m), ellipe(m)
    return (e / (1.0 - m) - k) / (k - e)


def _solve_m(ratio: float) -> float:
    """Eccentricity² of the contact ellipse for a curvature ratio >= 1."""
    if ratio < 1.0 + 1e-12:
        return 0.0
    lo, hi = 1e-12, 0.5
    while _curvature_ratio(hi) < ratio:
        hi = 1.0 - (1.0 - hi) * 0.1
        if 1.0 - hi < 1e-15:
            raise InputError(f"curvature ratio {ratio:.6g} too large for the Hertz solution")
    return brentq(lambda m: _curvature_ratio(m) - ratio, lo, hi, xtol=1e-16, rtol=1e-15, maxiter=200)


def hertz_contact(A: float, B: float, N: float, E: float = 2.1e11, nu: float = 0.28) -> HertzContact:
    """Hertz solution for the gap coefficients ``A`` (rolling direction x) and ``B`` (lateral y) [1/m], load ``N`` [N].

    ``A`` and ``B`` are the coefficients of the undeformed gap h = A x² + B y², i.e. **half** the sums of the
    principal curvatures of the two bodies (Johnson's convention: a sphere of radius R on a plane has A = B = 1/(2R)).

    Johnson (1985) §4.2; CONTACT hzcalc3d.  Both curvatures must be > 0 (for a concave wheel tread B is
    the sum of the convex rail curvature and the negative wheel curvature; it must stay positive).

    Parameters
    ----------
    A, B : float
        Gap coefficients of h = A x² + B y² in the rolling (x) and lateral (y) directions [1/m], both > 0.
    N : float
        Normal load [N], > 0.
    E : float, optional
        Young's modulus of wheel and rail steel [Pa].
    nu : float, optional
        Poisson's ratio [1], in [0, 0.5).

    Returns
    -------
    HertzContact
        Semi-axes, approach, Hertz constant, peak pressure and load (SI units).
    """
    A = positive("combined curvature A", A)
    B = positive("combined curvature B", B)
    N = positive("normal load N", N)
    e_star = combined_modulus(E, nu)
    a_small, a_large = (A, B) if A <= B else (B, A)
    m = _solve_m(a_large / a_small)
    if m == 0.0:
        r_eff = 1.0 / (A + B)  # sphere-on-plane equivalent radius: A = B = 1/(2R)
        major = (3.0 * N * r_eff / (4.0 * e_star)) ** (1.0 / 3.0)
        minor = major
        p0 = 3.0 * N / (2.0 * math.pi * major * minor)
        delta = major * major / r_eff
    else:
        k, e = ellipk(m), ellipe(m)
        major = (3.0 * N * (k - e) / (2.0 * math.pi * e_star * m * a_small)) ** (1.0 / 3.0)
        minor = major * math.sqrt(1.0 - m)
        p0 = 3.0 * N / (2.0 * math.pi * major * minor)
        delta = p0 * minor * k / e_star
    a, b = (major, minor) if A <= B else (minor, major)
    return HertzContact(a=float(a), b=float(b), delta=float(delta), C_H=float(N / delta**1.5), p0=float(p0), N=N,
                        e2=float(m))


def hertz_constant(A: float, B: float, E: float = 2.1e11, nu: float = 0.28) -> float:
    """Hertz constant C_H = N/δ^1.5 [N/m^1.5] for combined curvatures A, B (independent of N; Johnson §4.2).

    Parameters
    ----------
    A, B, E, nu : float
        As in :func:`hertz_contact` (units there).

    Returns
    -------
    float
        C_H [N/m^1.5].
    """
    return hertz_contact(A, B, 1.0e5, E, nu).C_H


def hertz_load(delta, C_H: float):
    """Hertz normal force N = C_H · max(δ, 0)^1.5 [N] for approach δ [m] (array or scalar).

    Parameters
    ----------
    delta : float or array_like
        Normal approach δ [m]; negative values (separation) give zero force.
    C_H : float
        Hertz constant [N/m^1.5].

    Returns
    -------
    float or numpy.ndarray
        Normal force [N].
    """
    d = np.maximum(np.asarray(delta, dtype=float), 0.0)
    return C_H * d**1.5
