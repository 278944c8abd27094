"""Kriging surrogate model (Ye et al., Section 3.2, Eqs. 6–13) as a scikit-learn style estimator.

Model (Eq. 6): y(x) = f(x)ᵀβ + Z(x), Cov[Z(xᵢ), Z(xⱼ)] = σ² R(θ, xᵢ, xⱼ) (Eq. 7, Gaussian correlation; exponential
and Matérn 3/2, 5/2 are offered too). β and σ² by generalised least squares (Eqs. 10, 11), θ by maximising the
concentrated likelihood (Eq. 9), prediction by Eq. (12) and its mean squared error by the universal-Kriging form
(Eq. 13 for a constant regression). Inputs and output are normalised as the DACE toolbox does (column mean and sample
standard deviation, ddof = 1); θ is expressed in that normalised-input convention, so θ = [1.25, 1.25] means
R = exp(−1.25·(Δx₁/s₁)² − 1.25·(Δx₂/s₂)²) with s the training columns' standard deviations.

Two ways to find θ:

* ``mode="ml"`` (default): maximise the likelihood over log θ inside ``theta_bounds`` with bounded Nelder–Mead
  (derivative-free: the refused-θ region makes the objective discontinuous) from ``n_starts`` deterministic starts
  (``theta0`` if given, else the geometric centre of the bounds, then a seeded Latin hypercube in log θ); the best
  start wins.
* ``mode="dace"``: the DACE toolbox's ``boxmin`` pattern search (:mod:`trackdamage.surrogate.dace`), default
  θ₀ = 10, bounds [0.1, 20] — the toolbox manual's example values, which reproduce the paper's θ (see that module).

Regularisation (the stated nugget rule): R is always factorised as R + μI with μ = ``nugget`` or, by default,
μ = (10 + n)·eps (DACE's rule, eps = 2.2e-16, n = number of training points). A θ for which R + μI is not numerically
positive definite (Cholesky fails) is refused during the search, as in DACE; in ``mode="ml"`` a θ is also refused
when the LAPACK estimate of the 1-norm condition number of R + μI exceeds ``MAX_CONDITION`` = 1e12 (beyond that
fewer than about four of the sixteen significant digits survive in the solves; DACE itself has no such check, so
``mode="dace"`` does not apply it). If no θ tried is usable the fit raises :class:`~trackdamage.errors.InputError`
suggesting a larger lower θ bound or an explicit ``nugget`` (which is then added to the diagonal of R as given).
The 2-norm condition number of the R + μI finally used is reported as ``condition_number_``. The correlation
vector r(x) carries no nugget, so with the tiny default μ the model still interpolates the data (to about μ·cond(R)
relative).

Eq. (13) as printed in the paper has the denominator 1ᵀR⁻¹r; the ordinary-Kriging MSE (Sacks, Welch, Mitchell &
Wynn, *Design and analysis of computer experiments*, Statist. Sci. 4 (1989) 409–435; Lophaven et al. 2002, DACE
manual Section 3) has 1ᵀR⁻¹1 there: ŝ² = σ²[1 − rᵀR⁻¹r + (1 − 1ᵀR⁻¹r)²/(1ᵀR⁻¹1)]. The printed form is a typo:
far from the data (r → 0) it divides by 1ᵀR⁻¹r → 0 and blows up instead of tending to σ²(1 + 1/1ᵀR⁻¹1), and
its last term turns negative wherever 1ᵀR⁻¹r < 0 (the tests check the corrected form against the model and show
that the printed one differs). We use the general universal-Kriging form σ²(1 + uᵀ(FᵀR⁻¹F)⁻¹u − rᵀR⁻¹r),
u = FᵀR⁻¹r − f(x), which equals the corrected Eq. (13) for a constant regression (a test checks this).

Noisy Kriging (beyond the paper, whose simulations are deterministic for a given irregularity seed): when the
responses are means of replicated runs, each carries a noise ε_i (independent, zero mean) and the model becomes
y_i = f(x_i)ᵀβ + Z(x_i) + ε_i, Cov[y] = σ²R + N, N = diag(τ_i²) (Rasmussen & Williams, *Gaussian Processes for
Machine Learning*, MIT Press 2006, Sections 2.2 and 5.4: the "nugget"/observation noise; Forrester, Sóbester & Keane,
*Engineering Design via Surrogate Modelling*, Wiley 2008, Section 6.2 "regression Kriging"). Two forms:

* ``noise="homoscedastic"``: N = λσ²I with λ (the noise variance relative to the process variance, in normalised
  units) estimated by maximum likelihood jointly with θ (``mode="ml"``, λ within ``noise_bounds``); σ² is still
  concentrated out (Eq. 11 with R + (μ + λ)I in place of R).
* ``fit(X, y, noise_variance=τ²)``: N = diag(τ_i²) given per point (original units of y: e.g. the variance sd²/n of a
  mean of n replicates). σ² then no longer concentrates out; it is estimated jointly with θ (and λ, if
  ``noise="homoscedastic"`` is set too, the two noises add) by maximising
  ln L = −½[ln|Σ| + (y − Fβ)ᵀΣ⁻¹(y − Fβ)], Σ = σ²(R + μI) + N, β by GLS (same expression as Eq. 9 at σ̂²).

Prediction (Eq. 12) then uses Σ for the data and σ²r(x) for the covariance with a new point, so the model smooths
instead of interpolating the noisy samples; ``predict(..., return_std=True)`` returns the RMSE of the predicted MEAN
surface f(x)ᵀβ + Z(x) (σ²[1 + uᵀ(FᵀΣ̃⁻¹F)⁻¹u − rᵀΣ̃⁻¹r], Σ̃ = Σ/σ²), without the noise of a new observation.
``noise=None`` (default) and no ``noise_variance`` is exactly the interpolating model above.

This module holds the estimator; the likelihood search is in :mod:`.likelihood`, the JSON schema in
:mod:`.persistence`, the input checks in :mod:`._inputs` and the DACE algebra in :mod:`.dace` (names such as
:func:`dace_nugget`, :func:`noisy_objective` and :data:`MAX_CONDITION` stay importable from here).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.linalg import solve_triangular

from ..errors import InputError
from . import dace, persistence
from ._inputs import _as_matrix, _as_vector, _check_duplicates, _check_finite, _check_noise_variance, _number_array
from .likelihood import (
    MAX_CONDITION,
    _log_likelihood,
    _ml_search,
    _ml_search_noisy,
    _noisy_log_likelihood,
    dace_nugget,
    noisy_objective,
)
from .persistence import READABLE_SCHEMA_VERSIONS, SCHEMA, SCHEMA_VERSION

__all__ = ["Kriging", "theta_from_length_scale", "dace_nugget", "noisy_objective", "MAX_CONDITION", "NOISE_MODES",
           "SCHEMA", "SCHEMA_VERSION", "READABLE_SCHEMA_VERSIONS"]

_DACE_THETA0 = 10.0
_DACE_BOUNDS = (0.1, 20.0)
_ML_BOUNDS = (1e-2, 1e2)
NOISE_MODES = (None, "homoscedastic")
_NOISE_BOUNDS = (1e-10, 10.0)  # lambda = noise variance / process variance (normalised units)


class Kriging:
    """Kriging surrogate, ``fit(X, y)`` / ``predict(X, return_std=False)`` after scikit-learn's conventions.

    Parameters
    ----------
    regression : "constant" | "linear" | "quadratic"
        Regression polynomial f(x) in the normalised inputs (DACE regpoly0/1/2, same column order).
    correlation : "gauss" | "exp" | "matern32" | "matern52"
        gauss r = exp(−Σθ d²) (paper Eq. 7); exp r = exp(−Σθ|d|) (DACE correxp, a product of 1-D exponentials);
        matern32/52 Matérn ν = 3/2, 5/2 of h = sqrt(Σθ d²) (θ = 1/ℓ², ℓ scikit-learn's length scale).
    mode : "ml" | "dace"
        How θ is found (see module docstring).
    log_response : bool
        Fit log(y) (every y must be > 0). ``predict`` then returns exp(ŷ_log), the MEDIAN of the log-normal
        predictive distribution (not its mean), and the returned std is the delta-method transform
        exp(ŷ_log)·s_log (first order; it is not the exact log-normal standard deviation).
    theta0 : float or sequence, optional
        Starting θ (normalised convention). Default: 10 in dace mode; in ml mode the geometric centre of the bounds.
    theta_bounds : (low, high) or sequence of pairs, optional
        Bounds on θ. Default (0.1, 20) in dace mode, (0.01, 100) in ml mode.
    nugget : float, optional
        μ added to the diagonal of R; default (10 + n)·eps (DACE). Only the default is allowed in dace mode.
    n_starts : int
        Number of optimiser starts in ml mode.
    random_state : int
        Seed of the Latin hypercube of starts (the fit is deterministic for a given seed).
    noise : None | "homoscedastic"
        None: no noise term (the model interpolates, as DACE). "homoscedastic": one noise variance λσ² for every
        point, λ estimated by maximum likelihood (``mode="ml"`` only). Per-point noise is given to :meth:`fit`.
    noise_bounds : (low, high)
        Bounds on λ (noise variance relative to the process variance); default (1e-10, 10).

    Fitted attributes
    -----------------
    theta_, beta_ (regression coefficients for normalised inputs and normalised output), sigma2_ (process variance σ̂²
    in original output units, or in units of log(y)² with log_response), log_likelihood_, condition_number_,
    nugget_, X_mean_, X_std_, y_mean_, y_std_ (of y, or of log y), n_features_in_, feature_names_in_ (DataFrame
    input only), X_train_, y_train_ (original units), bounds_ ((2, m): training box min and max per input),
    noise_level_ (λ, 0 without homoscedastic noise), noise_variance_ ((n,): total noise variance of each training
    response in original units, of log y with log_response; zeros for an interpolating model).

    ``log_likelihood_`` is Eq. (9) evaluated at σ̂² (Eq. 11), i.e. the concentrated log-likelihood
    ln L(θ) = −½ [n ln σ̂² + ln|R + μI| + n], with σ̂² in NORMALISED output units (variance of Y/ y_std) and the
    additive constant −(n/2) ln 2π omitted. It is −(n/2)(ln ψ + 1) with DACE's objective ψ = σ̂²|R|^(1/n), so the
    value is comparable between modes for the same data, regression, correlation and nugget.
    """

    def __init__(
        self,
        regression: str = "constant",
        correlation: str = "gauss",
        mode: str = "ml",
        log_response: bool = False,
        theta0=None,
        theta_bounds=None,
        nugget: float | None = None,
        n_starts: int = 8,
        random_state: int = 0,
        noise: str | None = None,
        noise_bounds=None,
    ):
        self.regression = regression
        self.correlation = correlation
        self.mode = mode
        self.log_response = log_response
        self.theta0 = theta0
        self.theta_bounds = theta_bounds
        self.nugget = nugget
        self.n_starts = n_starts
        self.random_state = random_state
        self.noise = noise
        self.noise_bounds = noise_bounds

    # ---------------------------------------------------------------------------------------------------------------
    # scikit-learn plumbing
    # ---------------------------------------------------------------------------------------------------------------

    def get_params(self, deep: bool = True) -> dict:
        """The estimator's parameters (scikit-learn ``get_params``, used by ``clone`` and grid searches).

        Parameters
        ----------
        deep : bool
            Accepted for scikit-learn compatibility (there are no nested estimators).

        Returns
        -------
        dict
            The constructor parameters by name.
        """
        return {k: getattr(self, k) for k in _PARAMS}

    def set_params(self, **params) -> Kriging:
        """Set estimator parameters by name (scikit-learn ``set_params``).

        Parameters
        ----------
        **params
            Constructor parameters by name (see the class docstring); InputError for an unknown name.

        Returns
        -------
        Kriging
            self (unfitted state is not reset; call :meth:`fit` again).
        """
        for k, v in params.items():
            if k not in _PARAMS:
                raise InputError(f"unknown Kriging parameter {k!r}")
            setattr(self, k, v)
        return self

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={getattr(self, k)!r}" for k in _PARAMS)
        return f"Kriging({args})"

    # ---------------------------------------------------------------------------------------------------------------
    # fitting
    # ---------------------------------------------------------------------------------------------------------------

    def fit(self, X, y, noise_variance=None) -> Kriging:
        """Fit the model to training inputs ``X`` (n, m) and responses ``y`` (n,); returns self.

        ``noise_variance`` (n,), optional: the variance τ_i² of the noise of each response, in the units of y squared
        (for a mean of n_i replicates with sample standard deviation s_i: s_i²/n_i). The model then smooths the data
        (module docstring, "Noisy Kriging"); needs ``mode="ml"``. With ``log_response`` it is converted to the
        variance of log y by the delta method, τ_i²/y_i².

        Parameters
        ----------
        X : (n, m) array_like or pandas.DataFrame
            Training inputs in their own units (e.g. flat length in mm, speed in km/h); a DataFrame's column names
            are kept as ``feature_names_in_``.
        y : (n,) array_like or pandas.Series
            Training responses in their own units (> 0 with ``log_response``).
        noise_variance : (n,) array_like, optional
            Noise variance τ_i² of each response, units of y squared.

        Returns
        -------
        Kriging
            self, fitted.
        """
        self._check_params()
        X, names = _as_matrix(X, "X")
        y = _as_vector(y, "y")
        n, m = X.shape
        if y.shape[0] != n:
            raise InputError(f"X has {n} rows but y has {y.shape[0]}; they must be equal")
        _check_finite(X, "X")
        _check_finite(y[:, None], "y")
        tau2 = None
        if noise_variance is not None:
            tau2 = _check_noise_variance(noise_variance, n)
            if self.mode == "dace":
                raise InputError("noise_variance needs mode='ml': the DACE toolbox has no noise model")
        noisy = self.noise is not None or tau2 is not None
        if self.log_response:
            bad = np.flatnonzero(y <= 0)
            if bad.size:
                raise InputError(
                    f"log_response=True needs y > 0, but y[{bad[0]}] = {y[bad[0]]!r} (row {bad[0]}"
                    f"{'' if bad.size == 1 else f' and {bad.size - 1} more'})"
                )
        if not noisy:  # with a noise term repeated points are fine: they average
            _check_duplicates(X)
        p = dace.n_regression_terms(self.regression, m)
        if n < p:
            raise InputError(
                f"{n} training points are fewer than the {p} terms of the {self.regression!r} regression"
            )
        if n < 2:
            raise InputError("at least 2 training points are needed")
        nugget = dace_nugget(n) if self.nugget is None else float(self.nugget)
        Sn, Yn, Ssc, Ysc, par = self._problem(X, y, nugget, max_cond=None if self.mode == "dace" else MAX_CONDITION)
        lob, upb = self._bounds(m)
        t0 = self._theta0(m, lob, upb)

        tau2n = None if tau2 is None else self._tau2_normalised(tau2, y, Ysc[1, 0])
        lam, s2n = 0.0, None
        if not noisy and self.mode == "dace":
            theta, psi, fit, _ = dace.boxmin(t0, lob, upb, par)
        elif not noisy:
            theta, psi, fit = _ml_search(par, t0, lob, upb, self.n_starts, self.random_state)
        else:
            theta, lam, s2n, psi, fit = _ml_search_noisy(
                par, t0, lob, upb, self._noise_bounds() if self.noise == "homoscedastic" else None, tau2n,
                self.n_starts, self.random_state,
            )
        if not np.isfinite(psi) or fit is None:
            raise InputError(
                f"R + {nugget:.3g}*I is not positive definite (or has condition > {MAX_CONDITION:g}) for any theta "
                f"tried in [{lob.min():g}, {upb.max():g}]; raise the lower theta bound or give a larger nugget"
            )

        loglik = _log_likelihood(psi, n) if not noisy else _noisy_log_likelihood(psi, n)
        self._set_fitted(X, y, names, theta, fit, nugget, loglik, lam, tau2, tau2n, s2n, Sn, Yn, Ssc, Ysc)
        return self

    def _problem(self, X, y, nugget, max_cond):
        """Normalised training data (DACE ``dacefit``) and the likelihood problem at nugget μ.

        Returns (Sn, Yn, Ssc, Ysc, par): normalised X and y (of log y with ``log_response``), their (2, ·) mean/std
        rows and the :class:`dace._Par` that :func:`dace.objfunc` evaluates; ``max_cond`` as in ``_Par``.
        """
        yt = np.log(y) if self.log_response else y
        Sn, Yn, Ssc, Ysc = dace.normalise(X, yt[:, None])
        D, ij = dace.pair_differences(Sn)
        F = dace.REGRESSIONS[self.regression](Sn)
        par = dace._Par(corr=dace.CORRELATIONS[self.correlation], regr=dace.REGRESSIONS[self.regression],
                        y=Yn, F=F, D=D, ij=ij, mu=nugget, max_cond=max_cond)
        return Sn, Yn, Ssc, Ysc, par

    def _tau2_normalised(self, tau2, y, y_std) -> np.ndarray:
        """Given noise variances τ² (units of y²) in normalised output units; of log y (τ²/y², delta method)."""
        return (tau2 / y**2 if self.log_response else tau2) / y_std**2

    def _set_fitted(self, X, y, names, theta, fit, nugget, loglik, lam, tau2, tau2n, s2n, Sn, Yn, Ssc, Ysc) -> None:
        """Every fitted attribute from a fit at θ (by :meth:`fit`, or re-run at a stored θ by :meth:`from_dict`)."""
        n, m = X.shape
        self.theta_ = np.asarray(theta, dtype=float).copy()
        self.beta_ = fit.beta[:, 0].copy()
        sigma2_n = float(fit.sigma2[0]) if s2n is None else s2n
        self.sigma2_ = float(sigma2_n * Ysc[1, 0] ** 2)
        self.log_likelihood_ = loglik
        R = fit.C @ fit.C.T
        self.condition_number_ = float(np.linalg.cond(R))
        self.nugget_ = nugget
        self._set_noise(lam, tau2, tau2n, s2n, sigma2_n, Ysc[1, 0], n)
        self.X_mean_, self.X_std_ = Ssc[0].copy(), Ssc[1].copy()
        self.y_mean_, self.y_std_ = float(Ysc[0, 0]), float(Ysc[1, 0])
        self.n_features_in_ = m
        if names is not None:
            self.feature_names_in_ = np.asarray(names, dtype=object)
        elif hasattr(self, "feature_names_in_"):
            del self.feature_names_in_
        self.X_train_ = X.copy()
        self.y_train_ = y.copy()
        self.bounds_ = np.vstack([X.min(axis=0), X.max(axis=0)])
        self._store(Sn, Yn[:, 0], fit, sigma2_n)

    def _set_noise(self, lam, tau2, tau2n, s2n, sigma2_n, y_std, n) -> None:
        """noise_level_ (λ), noise_variance_ (total per-point noise variance, original units of y or log y), and
        what persistence needs (the given τ² as passed, σ² in normalised units when it was not concentrated out)."""
        self.noise_level_ = float(lam)
        given = np.zeros(n) if tau2n is None else tau2n
        self.noise_variance_ = (lam * sigma2_n + given) * y_std**2
        self._noise_given = None if tau2 is None else np.asarray(tau2, dtype=float).copy()
        self._sigma2_free = s2n

    def _store(self, Sn, Yn, fit, sigma2_n) -> None:
        self._S = Sn
        self._Yn = Yn
        self._C = fit.C  # Cholesky factor of R + μI (+ the noise, relative to σ²)
        self._Ft = fit.Ft
        self._G = fit.G
        self._gamma = fit.gamma[:, 0]
        self._sigma2_n = float(sigma2_n)

    def _check_params(self) -> None:
        if self.regression not in dace.REGRESSIONS:
            raise InputError(f"unknown regression {self.regression!r}; expected one of {sorted(dace.REGRESSIONS)}")
        if self.correlation not in dace.CORRELATIONS:
            raise InputError(
                f"unknown correlation {self.correlation!r}; expected one of {sorted(dace.CORRELATIONS)}"
            )
        if self.mode not in ("ml", "dace"):
            raise InputError(f"unknown mode {self.mode!r}; expected 'ml' or 'dace'")
        if self.nugget is not None:
            if self.mode == "dace":
                raise InputError("nugget cannot be set in mode='dace' (DACE uses (10+n)*eps)")
            nug = _number_array(self.nugget, "nugget").ravel()
            if nug.size != 1 or not math.isfinite(float(nug[0])) or float(nug[0]) < 0:
                raise InputError(f"nugget must be finite and >= 0, got {self.nugget!r}")
        if not isinstance(self.n_starts, (int, np.integer)) or self.n_starts < 1:
            raise InputError(f"n_starts must be an integer >= 1, got {self.n_starts!r}")
        if self.noise not in NOISE_MODES:
            raise InputError(f"unknown noise {self.noise!r}; expected None or 'homoscedastic'")
        if self.noise is not None and self.mode == "dace":
            raise InputError("noise='homoscedastic' needs mode='ml': the DACE toolbox has no noise model")
        if self.noise_bounds is not None:
            self._noise_bounds()

    def _noise_bounds(self) -> tuple[float, float]:
        b = _NOISE_BOUNDS if self.noise_bounds is None else self.noise_bounds
        try:
            lo, hi = (float(v) for v in b)
        except (TypeError, ValueError):
            raise InputError(f"noise_bounds must be (low, high), got {b!r}") from None
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo <= hi):
            raise InputError(f"noise_bounds must satisfy 0 < low <= high, got {b!r}")
        return lo, hi

    def _bounds(self, m: int) -> tuple[np.ndarray, np.ndarray]:
        b = self.theta_bounds
        if b is None:
            b = _DACE_BOUNDS if self.mode == "dace" else _ML_BOUNDS
        arr = _number_array(b, "theta_bounds")
        if arr.shape == (2,):
            arr = np.tile(arr, (m, 1))
        if arr.shape != (m, 2):
            raise InputError(f"theta_bounds must be (low, high) or {m} pairs, got {b!r}")
        lob, upb = arr[:, 0].copy(), arr[:, 1].copy()
        if not np.all(np.isfinite(arr)) or np.any(lob <= 0) or np.any(upb < lob):
            raise InputError(f"theta_bounds must satisfy 0 < low <= high, got {b!r}")
        return lob, upb

    def _theta0(self, m: int, lob: np.ndarray, upb: np.ndarray) -> np.ndarray:
        if self.theta0 is None:
            if self.mode == "dace":
                return np.full(m, _DACE_THETA0)
            return np.sqrt(lob * upb)
        t0 = _number_array(self.theta0, "theta0").ravel()
        if t0.size == 1:
            t0 = np.repeat(t0, m)
        if t0.size != m or not np.all(np.isfinite(t0)) or np.any(t0 <= 0):
            raise InputError(f"theta0 must be one positive number or {m} of them, got {self.theta0!r}")
        if self.mode == "ml":
            t0 = np.clip(t0, lob, upb)
        return t0

    # ---------------------------------------------------------------------------------------------------------------
    # prediction
    # ---------------------------------------------------------------------------------------------------------------

    def _check_fitted(self) -> None:
        if not hasattr(self, "theta_"):
            raise InputError("this Kriging model is not fitted yet; call fit(X, y) first")

    def _predict_normalised(self, X) -> tuple[np.ndarray, np.ndarray]:
        """Prediction and MSE/σ² in normalised units at the rows of X (original input units)."""
        self._check_fitted()
        X = self._input_matrix(X)
        sx = (X - self.X_mean_) / self.X_std_
        yn, mse_rel = dace.predict_normalised(  # Eq. (12) and the universal-Kriging MSE / σ²
            sx, self._S, self.theta_, dace.CORRELATIONS[self.correlation], dace.REGRESSIONS[self.regression],
            self.beta_, self._gamma, self._C, self._Ft, self._G,
        )
        return yn, np.maximum(mse_rel, 0.0)

    def predict(self, X, return_std: bool = False):
        """Predict at the rows of ``X`` (Eq. 12); with ``return_std`` also the RMSE sqrt(MSE) in original units.

        With ``log_response`` the prediction is exp of the log-space prediction (the log-normal median) and the std
        is exp(ŷ_log)·RMSE_log (delta method).

        Parameters
        ----------
        X : (k, m) array_like or pandas.DataFrame
            Prediction inputs in the training units (a DataFrame is matched by column name).
        return_std : bool
            Also return the RMSE.

        Returns
        -------
        mu : (k,) array
            Predictions, units of y.
        std : (k,) array
            RMSE of the predictions, units of y (only with ``return_std``).
        """
        yn, mse_rel = self._predict_normalised(X)
        mu = self.y_mean_ + self.y_std_ * yn
        s = np.sqrt(self._sigma2_n * mse_rel) * self.y_std_
        if self.log_response:
            mu = np.exp(mu)
            s = mu * s
        return (mu, s) if return_std else mu

    def _input_matrix(self, X) -> np.ndarray:
        names = getattr(self, "feature_names_in_", None)
        if names is not None and hasattr(X, "columns"):
            missing = [c for c in names if c not in X.columns]
            if missing:
                raise InputError(f"X lacks the column(s) {missing} the model was fitted with")
            X = X[list(names)]
        X, _ = _as_matrix(X, "X")
        if X.shape[1] != self.n_features_in_:
            raise InputError(f"X has {X.shape[1]} columns, the model was fitted with {self.n_features_in_}")
        _check_finite(X, "X")
        return X

    def score(self, X, y) -> float:
        """Coefficient of determination R² of ``predict(X)`` against ``y`` (scikit-learn's regressor score).

        Parameters
        ----------
        X : (k, m) array_like or pandas.DataFrame
            Inputs in the training units.
        y : (k,) array_like
            True responses, units of y.

        Returns
        -------
        float
            R² (dimensionless; NaN when y is constant).
        """
        y = _as_vector(y, "y")
        pred = self.predict(X)
        if pred.shape != y.shape:
            raise InputError(f"y has {y.shape[0]} values for {pred.shape[0]} rows of X")
        ss = float(np.sum((y - y.mean()) ** 2))
        return float(1.0 - np.sum((y - pred) ** 2) / ss) if ss > 0 else float("nan")

    # ---------------------------------------------------------------------------------------------------------------
    # leave-one-out
    # ---------------------------------------------------------------------------------------------------------------

    def loo_residuals(self) -> np.ndarray:
        """Leave-one-out residuals y_i − ŷ_(−i)(x_i) in ORIGINAL units, closed form (Dubrule 1983).

        θ, the nugget and the input/output normalisation are held at the full-data fit; β is re-estimated on the
        n − 1 remaining points (which the closed form does exactly). Closed form: with
        Q = R⁻¹ − R⁻¹F(FᵀR⁻¹F)⁻¹FᵀR⁻¹, the normalised residual is (QY)_i / Q_ii (O. Dubrule, *Cross validation of
        kriging in a unique neighborhood*, Math. Geol. 15 (1983) 687–699, Eqs. 9–10, extended to universal Kriging).
        With log_response the log-space LOO prediction is exponentiated before the residual is taken.

        Returns
        -------
        (n,) array
            The residual of each training point, units of y.
        """
        self._check_fitted()
        n = self._S.shape[0]
        Cinv = solve_triangular(self._C, np.eye(n), lower=True)  # C⁻¹, R⁻¹ = C⁻ᵀC⁻¹
        B = self._Ft.T @ Cinv  # FᵀR⁻¹ expressed through Ft = C⁻¹F: FᵀC⁻ᵀC⁻¹ = Ftᵀ C⁻¹
        Rinv = Cinv.T @ Cinv
        GtG = self._G.T @ self._G  # = FᵀR⁻¹F
        Q = Rinv - B.T @ np.linalg.solve(GtG, B)
        e_n = (Q @ self._Yn) / np.diag(Q)
        if self.log_response:
            log_pred = np.log(self.y_train_) - e_n * self.y_std_
            return self.y_train_ - np.exp(log_pred)
        return e_n * self.y_std_

    def loo(self) -> dict:
        """Leave-one-out cross-validation in original units with θ held at ``theta_``.

        Returns ``dict(rmse=..., max_abs=..., q2=...)``: RMSE of the LOO residuals, their largest absolute value and
        Q² = 1 − Σe²/Σ(y − ȳ)² (predictive coefficient of determination).
        """
        e = self.loo_residuals()
        y = self.y_train_
        ss = float(np.sum((y - y.mean()) ** 2))
        return {
            "rmse": float(np.sqrt(np.mean(e**2))),
            "max_abs": float(np.max(np.abs(e))),
            "q2": float(1.0 - np.sum(e**2) / ss) if ss > 0 else float("nan"),
        }

    # ---------------------------------------------------------------------------------------------------------------
    # persistence
    # ---------------------------------------------------------------------------------------------------------------

    def to_dict(self) -> dict:
        """Everything needed to predict, as JSON-ready plain types (versioned schema).

        Returns
        -------
        dict
            The stored model (:func:`trackdamage.surrogate.persistence.kriging_to_dict` lists the fields).
        """
        return persistence.kriging_to_dict(self)

    @classmethod
    def from_dict(cls, d: dict) -> Kriging:
        """Rebuild a fitted model from :meth:`to_dict` output; InputError for a wrong schema/version or bad content.

        Parameters
        ----------
        d : dict
            The stored model (schema ``trackdamage.kriging``, version 1 or 2).

        Returns
        -------
        Kriging
            The fitted model, predicting exactly as the one saved.
        """
        return persistence.kriging_from_dict(cls, d)

    def save_json(self, path) -> None:
        """Write the model as JSON (schema ``trackdamage.kriging``, version 2; version 1 files still load) to ``path``.

        Parameters
        ----------
        path : str or pathlib.Path
            File to write (overwritten).
        """
        persistence.save_json(self, path)

    @classmethod
    def load_json(cls, path) -> Kriging:
        """Read a model written by :meth:`save_json`; InputError (one line) for a missing, malformed or foreign file.

        Parameters
        ----------
        path : str or pathlib.Path
            The JSON file.

        Returns
        -------
        Kriging
            The fitted model.
        """
        return persistence.load_json(cls, path)


_PARAMS = ("regression", "correlation", "mode", "log_response", "theta0", "theta_bounds", "nugget", "n_starts",
           "random_state", "noise", "noise_bounds")


def theta_from_length_scale(length_scale: Sequence[float] | float, correlation: str = "gauss") -> np.ndarray:
    """θ equivalent to a scikit-learn length scale ℓ: gauss θ = 1/(2ℓ²); matern θ = 1/ℓ²; exp (1-D) θ = 1/ℓ.

    Parameters
    ----------
    length_scale : float or sequence of float
        scikit-learn kernel length scale(s) ℓ, in the normalised-input units of the model (ℓ > 0).
    correlation : "gauss" | "exp" | "matern32" | "matern52"
        The correlation model.

    Returns
    -------
    ndarray
        θ in the normalised-input convention (dimensionless).
    """
    ell = np.asarray(length_scale, dtype=float)
    if correlation == "gauss":
        return 1.0 / (2.0 * ell**2)
    if correlation in ("matern32", "matern52"):
        return 1.0 / ell**2
    if correlation == "exp":
        return 1.0 / ell
    raise InputError(f"unknown correlation {correlation!r}")
