"""The DACE toolbox's regression and correlation models, plus the Matérn correlations (used by :mod:`.dace`).

Source: S. N. Lophaven, H. B. Nielsen, J. Søndergaard, *DACE – A Matlab Kriging Toolbox*, version 2.0, IMM-TR-2002-12,
Technical University of Denmark, 2002, Section 2.1 (``regpoly0/1/2``) and Section 2.3 (``corrgauss``, ``correxp``);
the Matérn forms are from Rasmussen & Williams, *Gaussian Processes for Machine Learning*, MIT Press 2006, Eq. (4.17).
A regression model maps the (m, n) normalised sites to the (m, p) matrix F; a correlation model ``corr(theta, d)``
maps the (k, n) coordinate differences to k correlations.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..errors import InputError


# --------------------------------------------------------------------------------------------------------------------
# Regression models (DACE regpoly0 / regpoly1 / regpoly2)
# --------------------------------------------------------------------------------------------------------------------


def regpoly0(S: np.ndarray) -> np.ndarray:
    """Zero-order (constant) regression matrix, DACE ``regpoly0``: F = ones(m, 1).

    Parameters
    ----------
    S : (m, n) array
        Design sites (normalised inputs in the Kriging model; any units for the polynomial itself).

    Returns
    -------
    (m, p) array
        The regression matrix F, one row per site.
    """
    S = np.atleast_2d(S)
    return np.ones((S.shape[0], 1))


def regpoly1(S: np.ndarray) -> np.ndarray:
    """First-order regression matrix, DACE ``regpoly1``: F = [1, x_1, ..., x_n].

    Parameters
    ----------
    S : (m, n) array
        Design sites (normalised inputs in the Kriging model; any units for the polynomial itself).

    Returns
    -------
    (m, p) array
        The regression matrix F, one row per site.
    """
    S = np.atleast_2d(S)
    return np.hstack([np.ones((S.shape[0], 1)), S])


def regpoly2(S: np.ndarray) -> np.ndarray:
    """Second-order regression matrix, DACE ``regpoly2``: [1, x, x_1·x_{1..n}, x_2·x_{2..n}, ..., x_n²].

    Parameters
    ----------
    S : (m, n) array
        Design sites (normalised inputs in the Kriging model; any units for the polynomial itself).

    Returns
    -------
    (m, p) array
        The regression matrix F, one row per site.
    """
    S = np.atleast_2d(S)
    m, n = S.shape
    cols = [np.ones((m, 1)), S]
    for k in range(n):
        cols.append(S[:, k : k + 1] * S[:, k:])
    return np.hstack(cols)


REGRESSIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "constant": regpoly0,
    "linear": regpoly1,
    "quadratic": regpoly2,
}


def n_regression_terms(name: str, n_features: int) -> int:
    """Number of columns of the regression matrix of model ``name`` for ``n_features`` inputs.

    Parameters
    ----------
    name : "constant" | "linear" | "quadratic"
        Regression model (keys of :data:`REGRESSIONS`).
    n_features : int
        Number of inputs n.

    Returns
    -------
    int
        Number of regression terms p.
    """
    if name == "constant":
        return 1
    if name == "linear":
        return 1 + n_features
    if name == "quadratic":
        return 1 + n_features + n_features * (n_features + 1) // 2
    raise InputError(f"unknown regression {name!r}; expected one of {sorted(REGRESSIONS)}")


# --------------------------------------------------------------------------------------------------------------------
# Correlation models, corr(theta, d) with d the (k, n) array of coordinate differences in normalised units
# --------------------------------------------------------------------------------------------------------------------


def corrgauss(theta: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Gaussian correlation, DACE ``corrgauss`` and the paper's Eq. (7): r = exp(−Σ_j θ_j d_j²).

    Parameters
    ----------
    theta : float or (n,) array
        Correlation parameters θ_j > 0 (one per input, or one for all), normalised-input convention.
    d : (k, n) array
        Coordinate differences between pairs of sites, normalised inputs.

    Returns
    -------
    (k,) array
        Correlations r in [0, 1] (dimensionless).
    """
    theta = _theta_row(theta, d.shape[1])
    return np.exp(-np.sum(theta * d**2, axis=1))


def correxp(theta: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Exponential correlation, DACE ``correxp``: r = exp(−Σ_j θ_j |d_j|) (a product of 1-D exponentials).

    Parameters
    ----------
    theta : float or (n,) array
        Correlation parameters θ_j > 0 (one per input, or one for all), normalised-input convention.
    d : (k, n) array
        Coordinate differences between pairs of sites, normalised inputs.

    Returns
    -------
    (k,) array
        Correlations r in [0, 1] (dimensionless).
    """
    theta = _theta_row(theta, d.shape[1])
    return np.exp(-np.sum(theta * np.abs(d), axis=1))


def corrmatern32(theta: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Matérn ν = 3/2 correlation r = (1 + √3 h) exp(−√3 h), h = sqrt(Σ θ_j d_j²).

    Source: Rasmussen & Williams, *Gaussian Processes for Machine Learning*, 2006, Eq. (4.17). Not part of DACE.
    With this convention θ_j = 1/ℓ_j² for the length scale ℓ_j of scikit-learn's ``Matern(nu=1.5)``.

    Parameters
    ----------
    theta : float or (n,) array
        Correlation parameters θ_j > 0 (one per input, or one for all), normalised-input convention.
    d : (k, n) array
        Coordinate differences between pairs of sites, normalised inputs.

    Returns
    -------
    (k,) array
        Correlations r in [0, 1] (dimensionless).
    """
    theta = _theta_row(theta, d.shape[1])
    h = np.sqrt(3.0 * np.sum(theta * d**2, axis=1))
    return (1.0 + h) * np.exp(-h)


def corrmatern52(theta: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Matérn ν = 5/2 correlation r = (1 + √5 h + 5h²/3) exp(−√5 h), h = sqrt(Σ θ_j d_j²).

    Source: Rasmussen & Williams, *Gaussian Processes for Machine Learning*, 2006, Eq. (4.17). Not part of DACE.
    θ_j = 1/ℓ_j² for scikit-learn's ``Matern(nu=2.5)``.

    Parameters
    ----------
    theta : float or (n,) array
        Correlation parameters θ_j > 0 (one per input, or one for all), normalised-input convention.
    d : (k, n) array
        Coordinate differences between pairs of sites, normalised inputs.

    Returns
    -------
    (k,) array
        Correlations r in [0, 1] (dimensionless).
    """
    theta = _theta_row(theta, d.shape[1])
    h2 = 5.0 * np.sum(theta * d**2, axis=1)
    h = np.sqrt(h2)
    return (1.0 + h + h2 / 3.0) * np.exp(-h)


CORRELATIONS: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "gauss": corrgauss,
    "exp": correxp,
    "matern32": corrmatern32,
    "matern52": corrmatern52,
}


def _theta_row(theta: np.ndarray, n: int) -> np.ndarray:
    theta = np.asarray(theta, dtype=float).ravel()
    if theta.size == 1:
        theta = np.repeat(theta, n)
    if theta.size != n:
        raise InputError(f"theta has length {theta.size}, expected 1 or {n} (one per input)")
    return theta[None, :]


def _get(table: dict, name, kind: str):
    if callable(name):
        return name
    try:
        return table[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown {kind} {name!r}; expected one of {sorted(table)}") from None
