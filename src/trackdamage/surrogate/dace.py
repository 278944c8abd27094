"""A faithful re-implementation of the MATLAB DACE Kriging toolbox fitting procedure.

Source: S. N. Lophaven, H. B. Nielsen, J. Søndergaard, *DACE – A Matlab Kriging Toolbox*, version 2.0, Technical
Report IMM-TR-2002-12, Informatics and Mathematical Modelling, Technical University of Denmark, 2002 (Sections 2–5:
model, normalisation, generalised least squares, the objective ψ(θ) = σ²·|R|^(1/m), and the ``boxmin`` pattern
search of Section 5 / Appendix). The algorithm is re-written here from the documented procedure; names follow the
toolbox (``dacefit``, ``objfunc``, ``boxmin``, ``start``, ``explore``, ``move``, ``predictor``) so a reader can lay the
two side by side.

What is reproduced exactly
--------------------------
* ``dacefit`` normalisation: each column of S and of Y is centred by its mean and divided by its sample standard
  deviation (``std``, ddof = 1); a zero std is replaced by 1. θ lives in this normalised-input convention.
* Regression models ``regpoly0`` (constant), ``regpoly1`` (1, x₁..x_n) and ``regpoly2`` (1, x, then x_k·x_{k..n} for
  k = 1..n, the toolbox's column order). Correlations ``corrgauss`` r = exp(−Σ θ_j d_j²) and ``correxp``
  r = exp(−Σ θ_j |d_j|); any callable ``corr(theta, d)`` of the same form may be passed.
* ``objfunc``: R is assembled with ``1 + mu`` on the diagonal, mu = (10 + m)·eps (m = number of design sites,
  eps = 2.2e-16); Cholesky R = CᵀC (failure → ψ = +inf); F̃ = C⁻ᵀF, economy QR F̃ = QG; if rcond(G) < 1e-10 the
  point is rejected (ψ = +inf) unless cond(F) > 1e15, which is an error (poor combination of regression model and
  design sites); Ỹ = C⁻ᵀY, β = G⁻¹QᵀỸ, ρ = Ỹ − F̃β, σ² = Σρ²/m, ψ = Σσ² · Π diag(C)^(2/m).
* ``boxmin``: ``start`` (step factors D = 2^((1:p)/(p+2)), equality constraints get D = 1, starting values outside
  [lob, upb] are replaced by (lob·upb⁷)^(1/8) and, if more than one was, the starting-point improvement with
  d₀ = 16, d₁ = 2, α = min(log(lob/θ)/log(DD))/5 and up to four repeats per coordinate, then the swap of D[1] and
  D[jdom]), then kmax = 2 (p ≤ 2) or min(p, 4) iterations of ``explore`` (for each free coordinate: multiply by D_j,
  capped at upb, or if at a bound step by √D_j back inside; on failure try dividing by D_j, floored at lob; strict
  decrease ``ff < f`` required) and ``move`` (pattern move t·v with v = t/t_old, v squared after each success, stop at
  failure or when any coordinate touches a bound; afterwards D is rotated and raised to the power 0.25, or to 0.2
  when explore did not move).
* ``predictor``: ŷ = f(x)ᵀβ + r(x)ᵀγ with γ = R⁻¹(Y − Fβ) and the MSE σ²(1 + uᵀ(F̃ᵀF̃)⁻¹u − r̃ᵀr̃), r̃ = C⁻ᵀr,
  u = F̃ᵀr̃ − f(x), in original units (σ² multiplied by the square of the output std).

The paper's θ values (Ye et al., Section 4.2)
---------------------------------------------
The paper reports θ = [1.25, 1.25], [0.625, 1.25], [1.25, 1.25] and [2.5, 1.7678] for q_TS, q_TCF, q_AW, q_RCF.
All four are 1.25·2^(k/2), i.e. ``boxmin`` iterates. FOUND: they are reproduced exactly, all four with one setting,
by ``dacefit`` with ``regpoly0`` (constant regression), ``corrgauss``, θ₀ = [10, 10], lob = [0.1, 0.1],
upb = [20, 20] (the DACE manual's own example values) when the design-matrix columns are ordered **[v, L_f]**
(speed first, the way Table B1 is laid out), θ then being listed as [θ_v, θ_Lf]. For q_TS the search visits
explore (8.41, 7.07), moves (7.07, 5), (5, 2.5), explore (4.59, 2.39), moves (4.20, 2.29), (3.54, 2.10), (2.5, 1.77),
(1.25, 1.25) and stops after kmax = 2 iterations (the next move, (0.31, 0.63), is worse). Checked with the
Table B1 data (:func:`trackdamage.data.load_table_b1`, indices by
:func:`trackdamage.damage.indices.quantification_indices`):

* the same four vectors come out for any lob in {1e-3, 1e-2, 0.1, 0.5} and upb in {10, 20, 50, 100, 200, 1000},
  but not for lob = 1 nor for θ₀ in {1, 2, 5, 8, 16, 20, 50, 100} (θ₀ = 10 is needed);
* the row order does not matter (speed-major, flat-length-major and random permutations give the same θ);
* with columns [L_f, v] — the order the paper's text states, "x = [L_f, v]" — the step factors D = [2^¼, 2^½] fall
  on the other inputs and the result differs (e.g. q_TS → θ_Lf = 2.1022, θ_v = 0.5731); linear and quadratic
  regressions (several θ₀/bounds tried) do not reproduce all four either.

So the paper's θ are most likely listed in [v, L_f] order, or the model was fitted with speed as the first column.
They are not likelihood maxima: boxmin stops early, and ``Kriging(mode="ml")`` finds a higher likelihood for each
index (asserted in ``tests/regression/test_dace_theta.py``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

EPS = float(np.finfo(float).eps)

# The setting that reproduces the paper's theta values (see module docstring).
PAPER_THETA_FINDING = dict(
    regr="constant", corr="gauss", theta0=10.0, lob=0.1, upb=20.0, columns=("speed_kmh", "flat_length_mm")
)


# --------------------------------------------------------------------------------------------------------------------
# Regression models (DACE regpoly0 / regpoly1 / regpoly2)
# --------------------------------------------------------------------------------------------------------------------


def regpoly0(S: np.ndarray) -> np.ndarray:
    """Zero-order (constant) regression matrix, DACE ``regpoly0``: F = ones(m, 1).

    Parameters
    ----------
    S : numpy.ndarray
        (m, n) sites, normalised inputs [1].
    """
    S = np.atleast_2d(S)
    return np.ones((S.shape[0], 1))


def regpoly1(S: np.ndarray) -> np.ndarray:
    """First-order regression matrix, DACE ``regpoly1``: F = [1, x_1, ..., x_n].

    Parameters
    ----------
    S : numpy.ndarray
        As in :func:`regpoly0`.
    """
    S = np.atleast_2d(S)
    return np.hstack([np.ones((S.shape[0], 1)), S])


def regpoly2(S: np.ndarray) -> np.ndarray:
    """Second-order regression matrix, DACE ``regpoly2``: [1, x, x_1·x_{1..n}, x_2·x_{2..n}, ..., x_n²].

    Parameters
    ----------
    S : numpy.ndarray
        As in :func:`regpoly0`.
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
    name : str
        ``"constant"``, ``"linear"`` or ``"quadratic"``.
    n_features : int
        Number of inputs.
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
    theta : numpy.ndarray
        (n,) correlation parameters θ_j, for normalised inputs [1].
    d : numpy.ndarray
        (k, n) differences between normalised sites [1].
    """
    theta = _theta_row(theta, d.shape[1])
    return np.exp(-np.sum(theta * d**2, axis=1))


def correxp(theta: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Exponential correlation, DACE ``correxp``: r = exp(−Σ_j θ_j |d_j|) (a product of 1-D exponentials).

    Parameters
    ----------
    theta, d : numpy.ndarray
        As in :func:`corrgauss`.
    """
    theta = _theta_row(theta, d.shape[1])
    return np.exp(-np.sum(theta * np.abs(d), axis=1))


def corrmatern32(theta: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Matérn ν = 3/2 correlation r = (1 + √3 h) exp(−√3 h), h = sqrt(Σ θ_j d_j²).

    Source: Rasmussen & Williams, *Gaussian Processes for Machine Learning*, 2006, Eq. (4.17). Not part of DACE.
    With this convention θ_j = 1/ℓ_j² for the length scale ℓ_j of scikit-learn's ``Matern(nu=1.5)``.

    Parameters
    ----------
    theta, d : numpy.ndarray
        As in :func:`corrgauss`.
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
    theta, d : numpy.ndarray
        As in :func:`corrgauss`.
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


# --------------------------------------------------------------------------------------------------------------------
# Fitting
# --------------------------------------------------------------------------------------------------------------------


@dataclass
class DaceFit:
    """Quantities of one objective evaluation (DACE's ``fit`` structure), all in normalised units."""

    sigma2: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    C: np.ndarray  # lower-triangular Cholesky factor, R = C Cᵀ
    Ft: np.ndarray
    G: np.ndarray  # upper-triangular QR factor of Ft (DACE stores its transpose)


@dataclass
class DaceModel:
    """A fitted DACE model (the toolbox's ``dmodel``)."""

    regr: Callable
    corr: Callable
    theta: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    sigma2: np.ndarray  # in original output units (sY² · σ²)
    S: np.ndarray  # normalised design sites
    Ssc: np.ndarray  # (2, n): mean and std of S
    Ysc: np.ndarray  # (2, q): mean and std of Y
    C: np.ndarray
    Ft: np.ndarray
    G: np.ndarray
    objective: float  # ψ(θ) at theta
    perf: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))  # (p+2, nv) like DACE's perf.perf


@dataclass
class _Par:
    corr: Callable
    regr: Callable
    y: np.ndarray
    F: np.ndarray
    D: np.ndarray
    ij: np.ndarray
    mu: float | np.ndarray  # scalar (DACE) or one diagonal term per point (noisy Kriging, kriging.py)
    max_cond: float | None = None  # not in DACE: refuse theta whose R has a larger (estimated 1-norm) condition


def normalise(S: np.ndarray, Y: np.ndarray):
    """DACE ``dacefit`` normalisation: (S − mean)/std and (Y − mean)/std per column, std with ddof=1, 0 → 1.

    Parameters
    ----------
    S : numpy.ndarray
        (m, n) design sites, in the inputs' units.
    Y : numpy.ndarray
        (m, q) responses, in the responses' units.
    """
    mS, sS = S.mean(axis=0), S.std(axis=0, ddof=1)
    mY, sY = Y.mean(axis=0), Y.std(axis=0, ddof=1)
    sS = np.where(sS == 0.0, 1.0, sS)
    sY = np.where(sY == 0.0, 1.0, sY)
    return (S - mS) / sS, (Y - mY) / sY, np.vstack([mS, sS]), np.vstack([mY, sY])


def pair_differences(S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Differences S_k − S_l for all pairs k < l in DACE order (k outer, l inner), and the (k, l) index pairs.

    Parameters
    ----------
    S : numpy.ndarray
        (m, n) sites, normalised inputs [1].
    """
    m = S.shape[0]
    ii, jj = np.triu_indices(m, k=1)
    return S[ii] - S[jj], np.column_stack([ii, jj])


def objfunc(theta: np.ndarray, par: _Par) -> tuple[float, DaceFit | None]:
    """DACE objective ψ(θ) = Σσ² · |R|^(1/m) and the fit quantities; (+inf, None) where R or F̃ is unusable.

    Parameters
    ----------
    theta : numpy.ndarray
        Correlation parameters θ [1].
    par : _Par
        The fit's fixed data (normalised sites and responses, regression matrix).
    """
    m = par.F.shape[0]
    r = par.corr(np.asarray(theta, dtype=float), par.D)
    R = np.diag(np.broadcast_to(1.0 + np.asarray(par.mu, dtype=float), (m,))).copy()
    R[par.ij[:, 0], par.ij[:, 1]] = r
    R[par.ij[:, 1], par.ij[:, 0]] = r
    try:
        C = np.linalg.cholesky(R)  # lower, R = C Cᵀ (DACE: C = chol(R)', the same factor)
    except np.linalg.LinAlgError:
        return np.inf, None
    if par.max_cond is not None:
        from scipy.linalg.lapack import dpocon

        rcond, info = dpocon(C, np.linalg.norm(R, 1), uplo="L")
        if info != 0 or rcond * par.max_cond < 1.0:
            return np.inf, None
    Ft = _solve_lower(C, par.F)
    Q, G = np.linalg.qr(Ft, mode="reduced")
    if _rcond(G) < 1e-10:
        if np.linalg.cond(par.F) > 1e15:
            raise InputError("F is too ill conditioned: poor combination of regression model and design sites")
        return np.inf, None
    Yt = _solve_lower(C, par.y)
    beta = np.linalg.solve(G, Q.T @ Yt)
    rho = Yt - Ft @ beta
    sigma2 = np.sum(rho**2, axis=0) / m
    detR = np.prod(np.diag(C) ** (2.0 / m))
    obj = float(np.sum(sigma2) * detR)
    gamma = np.linalg.solve(C.T, rho)  # = R⁻¹(Y − Fβ)
    return obj, DaceFit(sigma2=sigma2, beta=beta, gamma=gamma, C=C, Ft=Ft, G=G)


def _solve_lower(C: np.ndarray, B: np.ndarray) -> np.ndarray:
    from scipy.linalg import solve_triangular

    return solve_triangular(C, B, lower=True)


def _rcond(G: np.ndarray) -> float:
    """Reciprocal 1-norm condition number (MATLAB ``rcond``; computed exactly rather than estimated)."""
    try:
        Ginv = np.linalg.inv(G)
    except np.linalg.LinAlgError:
        return 0.0
    n1 = np.linalg.norm(G, 1) * np.linalg.norm(Ginv, 1)
    return 0.0 if not np.isfinite(n1) or n1 == 0 else 1.0 / n1


def dacefit(
    S,
    Y,
    regr="constant",
    corr="gauss",
    theta0=10.0,
    lob=None,
    upb=None,
) -> DaceModel:
    """Fit a DACE Kriging model (toolbox ``dacefit``).

    Parameters follow the toolbox: ``S`` (m, n) design sites, ``Y`` (m,) or (m, q) responses, ``regr`` and ``corr``
    by name ("constant"/"linear"/"quadratic", "gauss"/"exp"/...) or as callables, ``theta0`` start (or the fixed
    value when ``lob``/``upb`` are None), bounds ``lob`` <= θ <= ``upb`` for the ``boxmin`` search.
    Raises :class:`InputError` for duplicate design sites, an underdetermined regression, bad θ/bounds, or when the
    whole parameter region is bad (DACE: "Bad parameter region. Try increasing upb").

    Parameters
    ----------
    S : array_like
        (m, n) design sites, in the inputs' units.
    Y : array_like
        (m,) or (m, q) responses, in the responses' units.
    regr : str or callable, optional
        Regression model.
    corr : str or callable, optional
        Correlation model.
    theta0 : float or array_like, optional
        Start (or fixed value) of θ, for normalised inputs [1].
    lob, upb : float or array_like, optional
        Bounds of θ [1].
    """
    regr_f = _get(REGRESSIONS, regr, "regression")
    corr_f = _get(CORRELATIONS, corr, "correlation")
    S = np.asarray(S, dtype=float)
    Y = np.asarray(Y, dtype=float)
    if S.ndim == 1:
        S = S[:, None]
    Y2 = Y[:, None] if Y.ndim == 1 else Y
    m, n = S.shape
    if Y2.shape[0] != m:
        raise InputError(f"S has {m} rows and Y has {Y2.shape[0]}; they must be equal")
    theta0 = np.asarray(theta0, dtype=float).ravel()
    if theta0.size == 1:
        theta0 = np.repeat(theta0, n)
    if theta0.size != n:
        raise InputError(f"theta0 has length {theta0.size}, expected {n}")
    if lob is not None or upb is not None:
        if lob is None or upb is None:
            raise InputError("give both lob and upb, or neither")
        lob = np.broadcast_to(np.asarray(lob, dtype=float).ravel(), (n,)).copy()
        upb = np.broadcast_to(np.asarray(upb, dtype=float).ravel(), (n,)).copy()
        if np.any(lob <= 0) or np.any(upb < lob):
            raise InputError(f"the bounds must satisfy 0 < lob <= upb, got lob={lob.tolist()}, upb={upb.tolist()}")
    elif np.any(theta0 <= 0):
        raise InputError(f"theta0 must be strictly positive, got {theta0.tolist()}")

    Sn, Yn, Ssc, Ysc = normalise(S, Y2)
    D, ij = pair_differences(Sn)
    dup = np.flatnonzero(np.sum(np.abs(D), axis=1) == 0)
    if dup.size:
        a, b = ij[dup[0]]
        raise InputError(f"multiple design sites are not allowed: rows {a} and {b} are the same point")
    F = regr_f(Sn)
    if F.shape[1] > m:
        raise InputError(f"least squares problem is underdetermined: {m} points for {F.shape[1]} regression terms")
    par = _Par(corr=corr_f, regr=regr_f, y=Yn, F=F, D=D, ij=ij, mu=(10.0 + m) * EPS)

    if lob is not None:
        theta, f, fit, perf = boxmin(theta0, lob, upb, par)
        if not np.isfinite(f):
            raise InputError("bad parameter region for theta: R is not positive definite anywhere tried; "
                             "try increasing upb")
    else:
        theta = theta0
        f, fit = objfunc(theta, par)
        perf = np.concatenate([theta, [f, 1.0]])[:, None]
        if not np.isfinite(f):
            raise InputError(f"bad point theta={theta.tolist()}: R is not positive definite")
    return DaceModel(
        regr=regr_f, corr=corr_f, theta=np.asarray(theta, dtype=float), beta=fit.beta, gamma=fit.gamma,
        sigma2=Ysc[1] ** 2 * fit.sigma2, S=Sn, Ssc=Ssc, Ysc=Ysc, C=fit.C, Ft=fit.Ft, G=fit.G, objective=f,
        perf=perf,
    )


# --------------------------------------------------------------------------------------------------------------------
# boxmin: pattern search in a box (DACE Section 5)
# --------------------------------------------------------------------------------------------------------------------


@dataclass
class _It:
    D: np.ndarray
    ne: np.ndarray
    lo: np.ndarray
    up: np.ndarray
    perf: list


def boxmin(t0, lo, up, par: _Par):
    """Minimise ψ(θ) over lo <= θ <= up by DACE's ``boxmin``; returns (θ, ψ, fit, perf (p+2, nv)).

    Parameters
    ----------
    t0 : numpy.ndarray
        Start θ [1].
    lo, up : numpy.ndarray
        Bounds of θ [1].
    par : _Par
        The fit's fixed data.
    """
    t, f, fit, it = _start(np.asarray(t0, float), np.asarray(lo, float), np.asarray(up, float), par)
    if np.isfinite(f):
        p = t.size
        kmax = 2 if p <= 2 else min(p, 4)
        for _ in range(kmax):
            th = t.copy()
            t, f, fit = _explore(t, f, fit, it, par)
            t, f, fit = _move(th, t, f, fit, it, par)
    return t, f, fit, np.array(it.perf).T


def _start(t0, lo, up, par):
    t = t0.astype(float).copy()
    p = t.size
    D = 2.0 ** (np.arange(1, p + 1) / (p + 2))
    ee = np.flatnonzero(up == lo)
    if ee.size:
        D[ee] = 1.0
        t[ee] = up[ee]
    ng = np.flatnonzero((t < lo) | (up < t))
    if ng.size:
        t[ng] = (lo[ng] * up[ng] ** 7) ** (1.0 / 8.0)
    ne = np.flatnonzero(D != 1)
    f, fit = objfunc(t, par)
    it = _It(D=D, ne=ne, lo=lo, up=up, perf=[np.concatenate([t, [f, 1.0]])])
    if not np.isfinite(f):
        return t, f, fit, it
    if ng.size > 1:  # try to improve the starting guess
        d0, d1, q = 16.0, 2.0, ng.size
        th, fh, jdom = t.copy(), f, ng[0]
        for k in range(q):
            j = ng[k]
            fk = fh
            DD = np.ones(p)
            DD[ng] = 1.0 / d1
            DD[j] = 1.0 / d0
            alpha = np.min(np.log(lo[ng] / th[ng]) / np.log(DD[ng])) / 5.0
            v = DD**alpha
            tk = th.copy()
            for _ in range(4):
                tt = tk * v
                ff, fitt = objfunc(tt, par)
                it.perf.append(np.concatenate([tt, [ff, 1.0]]))
                if ff <= fk:
                    tk, fk = tt, ff
                    if ff <= f:
                        t, f, fit, jdom = tt, ff, fitt, j
                else:
                    it.perf[-1][-1] = -1.0
                    break
        if jdom > 0:  # MATLAB: if jdom > 1 (1-based)
            D[[0, jdom]] = D[[jdom, 0]]
            it.D = D
    return t, f, fit, it


def _explore(t, f, fit, it: _It, par):
    for j in it.ne:
        tt = t.copy()
        DD = it.D[j]
        if t[j] == it.up[j]:
            atbd = True
            tt[j] = t[j] / np.sqrt(DD)
        elif t[j] == it.lo[j]:
            atbd = True
            tt[j] = t[j] * np.sqrt(DD)
        else:
            atbd = False
            tt[j] = min(it.up[j], t[j] * DD)
        ff, fitt = objfunc(tt, par)
        it.perf.append(np.concatenate([tt, [ff, 2.0]]))
        if ff < f:
            t, f, fit = tt, ff, fitt
        else:
            it.perf[-1][-1] = -2.0
            if not atbd:  # try decrease
                tt = tt.copy()
                tt[j] = max(it.lo[j], t[j] / DD)
                ff, fitt = objfunc(tt, par)
                it.perf.append(np.concatenate([tt, [ff, 2.0]]))
                if ff < f:
                    t, f, fit = tt, ff, fitt
                else:
                    it.perf[-1][-1] = -2.0
    return t, f, fit


def _move(th, t, f, fit, it: _It, par):
    p = t.size
    v = t / th
    rot = np.r_[np.arange(1, p), 0]
    if np.all(v == 1):
        it.D = it.D[rot] ** 0.2
        return t, f, fit
    rept = True
    while rept:
        tt = np.minimum(it.up, np.maximum(it.lo, t * v))
        ff, fitt = objfunc(tt, par)
        it.perf.append(np.concatenate([tt, [ff, 3.0]]))
        if ff < f:
            t, f, fit = tt, ff, fitt
            v = v**2
        else:
            it.perf[-1][-1] = -3.0
            rept = False
        if np.any((tt == it.lo) | (tt == it.up)):
            rept = False
    it.D = it.D[rot] ** 0.25
    return t, f, fit


# --------------------------------------------------------------------------------------------------------------------
# Prediction
# --------------------------------------------------------------------------------------------------------------------


def predictor(x, model: DaceModel) -> tuple[np.ndarray, np.ndarray]:
    """DACE ``predictor``: predictions ŷ(x) and MSE at the rows of ``x`` (original units), shapes (k, q).

    Parameters
    ----------
    x : array_like
        (k, n) prediction sites, in the inputs' units.
    model : DaceModel
        The fitted model.
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    sx = (x - model.Ssc[0]) / model.Ssc[1]
    k, n = sx.shape
    m = model.S.shape[0]
    dx = (sx[:, None, :] - model.S[None, :, :]).reshape(k * m, n)
    r = model.corr(model.theta, dx).reshape(k, m).T  # (m, k)
    f = model.regr(sx)  # (k, p)
    sy = f @ model.beta + r.T @ model.gamma
    y = model.Ysc[0] + model.Ysc[1] * sy
    rt = _solve_lower(model.C, r)
    u = model.Ft.T @ rt - f.T
    from scipy.linalg import solve_triangular

    v = solve_triangular(model.G, u, trans="T", lower=False)  # G'v = u  (DACE: v = G \ u with G stored transposed)
    mse_n = 1.0 + np.sum(v**2, axis=0) - np.sum(rt**2, axis=0)
    mse = np.outer(mse_n, model.sigma2)
    return y, mse
