"""Maximum-likelihood search for the Kriging hyperparameters (Ye et al., Section 3.2, Eq. 9).

θ (and, for noisy Kriging, the relative noise λ and the process variance σ²) are found by minimising
−(2/n) ln L − 1 over their logarithms inside bounds, by bounded Nelder–Mead (derivative-free: the refused-θ region
makes the objective discontinuous) from several deterministic starts (the given start, then a seeded Latin hypercube);
the best start wins. The interpolating model's objective is DACE's ln ψ (Lophaven, Nielsen & Søndergaard, *DACE – A
Matlab Kriging Toolbox*, IMM-TR-2002-12, 2002, Section 3); the noisy one is Rasmussen & Williams, *Gaussian Processes
for Machine Learning*, MIT Press 2006, Eq. 2.30 (see :func:`noisy_objective`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from . import dace

MAX_CONDITION = 1e12  # ml mode: refuse theta with a larger condition number of R + nugget*I
_SIGMA2_BOUNDS = (1e-8, 1e4)  # process variance in normalised output units, when it is not concentrated out
_REFUSED = 1e3  # objective of a refused point (R not positive definite); real values are O(1)–O(10)


def dace_nugget(n: int) -> float:
    """DACE's regularisation μ = (10 + n)·eps added to the diagonal of R (Lophaven et al. 2002, ``objfunc``).

    Parameters
    ----------
    n : int
        Number of training points.

    Returns
    -------
    float
        μ (dimensionless: R is a correlation matrix).
    """
    return (10.0 + n) * dace.EPS


def _log_likelihood(psi: float, n: int) -> float:
    """Concentrated log-likelihood −(n/2)(ln ψ + 1) = −½[n ln σ̂² + ln|R| + n] (Eq. 9 at σ̂² of Eq. 11)."""
    return float(-0.5 * n * (math.log(psi) + 1.0))


def _noisy_log_likelihood(f: float, n: int) -> float:
    """ln L = −(n/2)(f + 1) from the value f = −(2/n) ln L − 1 of :func:`noisy_objective`."""
    return float(-0.5 * n * (f + 1.0))


def _ml_search(par, t0, lob, upb, n_starts: int, seed: int):
    """Maximise the likelihood (minimise ln ψ) over log θ ∈ [log lob, log upb] by Nelder–Mead from several starts."""

    def obj(lt):
        psi, _ = dace.objfunc(np.exp(lt), par)
        return math.log(psi) if np.isfinite(psi) and psi > 0 else _REFUSED

    best_lt, best_val = _multistart_nelder_mead(obj, np.log(t0), np.log(lob), np.log(upb), n_starts, seed)
    if best_val >= _REFUSED:
        return np.exp(best_lt), np.inf, None
    theta = np.exp(best_lt)
    psi, fit = dace.objfunc(theta, par)
    return theta, psi, fit


def _multistart_nelder_mead(obj, z0, llo, lup, n_starts: int, seed: int):
    """Bounded Nelder–Mead from ``z0`` and ``n_starts − 1`` seeded Latin-hypercube starts in [llo, lup]; best wins."""
    from scipy.optimize import minimize
    from scipy.stats import qmc

    m = z0.size
    starts = [z0]
    if n_starts > 1:
        u = qmc.LatinHypercube(d=m, seed=seed).random(n_starts - 1)
        starts.extend(llo + u * (lup - llo))
    best_lt, best_val = None, np.inf
    fixed = llo == lup
    for s in starts:
        s = np.clip(s, llo, lup)
        v0 = obj(s)
        if v0 < best_val:
            best_lt, best_val = s, v0
        if np.all(fixed):
            continue
        res = minimize(obj, s, method="Nelder-Mead", bounds=list(zip(llo, lup)),
                       options={"xatol": 1e-5, "fatol": 1e-10, "maxfev": 300 * m})
        if res.fun < best_val:
            best_lt, best_val = np.clip(res.x, llo, lup), float(res.fun)
    return best_lt, best_val


def noisy_objective(theta, lam: float, s2n: float | None, par, tau2n: np.ndarray | None):
    """−(2/n) ln L − 1 of the noisy model and its fit (normalised units), (inf, None) where Σ is unusable.

    Σ/σ² = R + (μ + λ)I + diag(τ²)/σ² is factorised by :func:`dace.objfunc` (its diagonal term taken per point).
    Without given noise (``tau2n`` None) σ² is concentrated out and the value is ln ψ of DACE (Lophaven et al. 2002,
    Section 3). With given noise σ² = ``s2n`` is a parameter: with σ̂² = ρᵀ(Σ/σ²)⁻¹ρ/n and ln|Σ/σ²| = n ln(ψ/σ̂²),
    −(2/n) ln L − 1 = ln σ² + ln(ψ/σ̂²) + σ̂²/σ² − 1, which equals ln ψ at σ² = σ̂² (Rasmussen & Williams 2006,
    Eq. 2.30, with the GLS β of the constant/polynomial mean, their Section 2.7).

    Parameters
    ----------
    theta : (m,) array
        Correlation parameters θ > 0 in the normalised-input convention (dimensionless).
    lam : float
        λ ≥ 0, the homoscedastic noise variance relative to the process variance (0: none).
    s2n : float or None
        Process variance σ² in normalised output units (variance of y / y_std); None when σ² is concentrated out
        (``tau2n`` None).
    par : trackdamage.surrogate.dace._Par
        The training problem (normalised data, regression, correlation, nugget μ).
    tau2n : (n,) array or None
        Given noise variance of each response in normalised output units (τ² / y_std²); None for none.

    Returns
    -------
    f : float
        −(2/n) ln L − 1 (dimensionless; +inf where Σ is not usable).
    fit : trackdamage.surrogate.dace.DaceFit or None
        β, γ, the Cholesky factor of Σ/σ² and the other fit quantities; None where Σ is not usable.
    """
    diag = par.mu + lam if tau2n is None else par.mu + lam + tau2n / s2n
    psi, fit = dace.objfunc(theta, replace(par, mu=diag))
    if fit is None or not np.isfinite(psi) or psi <= 0:
        return np.inf, None
    if tau2n is None:
        return math.log(psi), fit
    sig_hat = float(fit.sigma2[0])
    if sig_hat <= 0:
        return np.inf, None
    return math.log(s2n) + math.log(psi / sig_hat) + sig_hat / s2n - 1.0, fit


def _ml_search_noisy(par, t0, lob, upb, lam_bounds, tau2n, n_starts: int, seed: int):
    """Maximise the noisy likelihood over z = [log θ, log λ (homoscedastic), log σ² (given noise)].

    Returns (θ, λ, σ² in normalised units or None when concentrated, −(2/n) ln L − 1, fit)."""
    m = t0.size
    llo, lup, z0 = [np.log(lob)], [np.log(upb)], [np.log(t0)]
    if lam_bounds is not None:
        lo, hi = np.log(lam_bounds[0]), np.log(lam_bounds[1])
        llo.append([lo]), lup.append([hi]), z0.append([0.5 * (lo + hi)])
    if tau2n is not None:
        lo, hi = np.log(_SIGMA2_BOUNDS[0]), np.log(_SIGMA2_BOUNDS[1])
        llo.append([lo]), lup.append([hi]), z0.append([0.0])  # σ² = 1: the variance of the normalised y
    llo, lup, z0 = np.concatenate(llo), np.concatenate(lup), np.concatenate(z0)

    def split(z):
        theta = np.exp(z[:m])
        k = m
        lam = 0.0
        if lam_bounds is not None:
            lam, k = float(np.exp(z[k])), k + 1
        s2n = float(np.exp(z[k])) if tau2n is not None else None
        return theta, lam, s2n

    def obj(z):
        f, _ = noisy_objective(*split(z), par, tau2n)
        return f if np.isfinite(f) else _REFUSED

    best, val = _multistart_nelder_mead(obj, z0, llo, lup, n_starts, seed)
    theta, lam, s2n = split(best)
    if val >= _REFUSED:
        return theta, lam, s2n, np.inf, None
    f, fit = noisy_objective(theta, lam, s2n, par, tau2n)
    return theta, lam, s2n, f, fit
