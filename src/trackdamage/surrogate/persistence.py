"""JSON (de)serialisation of a fitted :class:`~trackdamage.surrogate.kriging.Kriging` model (no pickle).

A model is stored as its parameters, the training data (original units), θ, the nugget μ and, for noisy Kriging, λ,
the given per-point noise variances and the free process variance; loading re-runs the factorisation at the stored
θ (:func:`trackdamage.surrogate.dace.objfunc`), so the loaded model predicts exactly as the saved one. Schema
``trackdamage.kriging``, version 2 (version 1 files, written before noisy Kriging, still load). Every field of a
file is checked and a malformed or foreign file raises a one-line :class:`~trackdamage.errors.InputError`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..errors import InputError
from . import dace
from .likelihood import _log_likelihood, _noisy_log_likelihood, noisy_objective

SCHEMA = "trackdamage.kriging"
SCHEMA_VERSION = 2  # 2: noise (noise, noise_bounds params; noise_level, noise_variance_given, sigma2_normalised)
READABLE_SCHEMA_VERSIONS = (1, 2)  # version 1 files (no noise) still load

#: largest magnitude a stored number may have: squares and sums of squares of the normalisation stay finite
_MAX_STORED_MAGNITUDE = 1e150


def kriging_to_dict(model) -> dict:
    """Everything a fitted model needs to predict, as JSON-ready plain types (versioned schema).

    Parameters
    ----------
    model : Kriging
        A fitted model (InputError if it is not fitted).

    Returns
    -------
    dict
        ``schema``, ``schema_version``, ``params`` (:meth:`Kriging.get_params`), ``feature_names_in``, ``X_train``
        and ``y_train`` (original units), ``theta`` (normalised-input convention), ``nugget``, ``log_likelihood``,
        ``condition_number``, ``noise_level`` (λ), ``noise_variance_given`` (units of y squared, or None) and
        ``sigma2_normalised`` (σ² in normalised output units when it was estimated, else None).
    """
    model._check_fitted()
    d = {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "params": model.get_params(),
        "feature_names_in": (
            [str(c) for c in model.feature_names_in_] if hasattr(model, "feature_names_in_") else None
        ),
        "X_train": model.X_train_.tolist(),
        "y_train": model.y_train_.tolist(),
        "theta": model.theta_.tolist(),
        "nugget": model.nugget_,
        "log_likelihood": model.log_likelihood_,
        "condition_number": model.condition_number_,
        "noise_level": model.noise_level_,
        "noise_variance_given": None if model._noise_given is None else model._noise_given.tolist(),
        "sigma2_normalised": model._sigma2_free,
    }
    p = d["params"]
    for k in ("theta0", "theta_bounds", "noise_bounds"):
        if p[k] is not None:
            p[k] = np.asarray(p[k], dtype=float).tolist()
    p["n_starts"] = int(p["n_starts"])
    p["random_state"] = int(p["random_state"])
    p["log_response"] = bool(p["log_response"])
    return d


def kriging_from_dict(cls, d: dict):
    """Rebuild a fitted model from :func:`kriging_to_dict` output.

    Parameters
    ----------
    cls : type
        The estimator class to build (:class:`~trackdamage.surrogate.kriging.Kriging` or a subclass).
    d : dict
        The stored model (schema ``trackdamage.kriging``, version 1 or 2).

    Returns
    -------
    Kriging
        The fitted model, predicting as the saved one. InputError (one line) for a wrong schema or version or
        malformed content.
    """
    if not isinstance(d, dict):
        raise InputError("Kriging model: expected a JSON object")
    if d.get("schema") != SCHEMA:
        raise InputError(f"not a Kriging model: schema is {d.get('schema')!r}, expected {SCHEMA!r}")
    if d.get("schema_version") not in READABLE_SCHEMA_VERSIONS:
        raise InputError(
            f"unsupported Kriging model schema_version {d.get('schema_version')!r}, expected one of "
            f"{', '.join(map(str, READABLE_SCHEMA_VERSIONS))}"
        )
    try:
        if not isinstance(d["params"], dict):
            raise TypeError(f"params must be an object, got {type(d['params']).__name__}")
        params = dict(d["params"])
        unknown = set(params) - set(cls().get_params())
        if unknown:
            raise InputError(f"Kriging model: unknown parameter(s) {sorted(unknown)}")
        model = cls(**params)
        model._check_params()
        X = np.asarray(d["X_train"], dtype=float)
        y = np.asarray(d["y_train"], dtype=float)
        theta = np.asarray(d["theta"], dtype=float)
        nugget = float(d["nugget"])
        names = d.get("feature_names_in")
        lam = float(d.get("noise_level") or 0.0)  # absent in schema version 1: no noise
        tau2 = d.get("noise_variance_given")
        tau2 = None if tau2 is None else np.asarray(tau2, dtype=float)
        s2n = d.get("sigma2_normalised")
        s2n = None if s2n is None else float(s2n)
    except InputError:
        raise
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"malformed Kriging model: {type(exc).__name__}: {exc}") from None
    _check_stored(model, d, X, y, theta, nugget, names, lam, tau2, s2n)
    Sn, Yn, Ssc, Ysc, par = model._problem(X, y, nugget, max_cond=None)
    n = X.shape[0]
    tau2n = None if tau2 is None else model._tau2_normalised(tau2, y, Ysc[1, 0])
    if lam == 0.0 and tau2 is None:
        psi, fit = dace.objfunc(theta, par)
        loglik = _log_likelihood(psi, n) if fit is not None else None
    else:
        f, fit = noisy_objective(theta, lam, s2n, par, tau2n)
        loglik = _noisy_log_likelihood(f, n)
    if fit is None:
        raise InputError("malformed Kriging model: R is not positive definite at the stored theta")
    if names is not None and len(names) != X.shape[1]:
        raise InputError("malformed Kriging model: feature_names_in has the wrong length")
    model._set_fitted(X, y, names, theta, fit, nugget, loglik, lam, tau2, tau2n, s2n, Sn, Yn, Ssc, Ysc)
    return model


def _check_stored(model, d, X, y, theta, nugget, names, lam, tau2, s2n) -> None:
    """InputError (one line) for stored arrays or numbers a fitted model cannot have."""
    if X.ndim != 2 or y.ndim != 1 or X.shape[0] != y.shape[0] or theta.shape != (X.shape[1],):
        raise InputError("malformed Kriging model: X_train, y_train and theta have inconsistent shapes")
    if X.shape[0] < 2 or X.shape[1] < 1:
        raise InputError(f"malformed Kriging model: X_train has shape {X.shape}, need at least 2 points")
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(y)) and np.all(np.isfinite(theta))):
        raise InputError("malformed Kriging model: non-finite numbers in X_train, y_train or theta")
    # the normalisation squares deviations: beyond ~1e150 they overflow to inf (e.g. +-1e308 in a forged file)
    big = max(float(np.max(np.abs(X))), float(np.max(np.abs(y))), float(np.max(theta)))
    if big > _MAX_STORED_MAGNITUDE:
        raise InputError(f"malformed Kriging model: a value of magnitude {big:.3g} in X_train, y_train or theta "
                         f"(at most {_MAX_STORED_MAGNITUDE:.0e} can be normalised)")
    if names is not None and (not isinstance(names, list) or not all(isinstance(v, str) for v in names)):
        raise InputError(f"malformed Kriging model: feature_names_in must be a list of strings, got {names!r}"[:200])
    if not isinstance(d.get("noise_level") or 0.0, (int, float)) or isinstance(d.get("noise_level"), bool):
        raise InputError("malformed Kriging model: noise_level must be a number")
    if np.any(theta <= 0) or not math.isfinite(nugget) or nugget < 0:
        raise InputError("malformed Kriging model: theta must be > 0 and nugget >= 0")
    if model.log_response and np.any(y <= 0):
        raise InputError("malformed Kriging model: log_response model with y_train <= 0")
    if not math.isfinite(lam) or lam < 0:
        raise InputError("malformed Kriging model: noise_level must be finite and >= 0")
    if tau2 is not None and (tau2.shape != y.shape or not np.all(np.isfinite(tau2)) or np.any(tau2 < 0)
                             or s2n is None or not math.isfinite(s2n) or s2n <= 0):
        raise InputError("malformed Kriging model: noise_variance_given needs one variance >= 0 per point "
                         "and sigma2_normalised > 0")


def save_json(model, path) -> None:
    """Write a fitted model as JSON (schema ``trackdamage.kriging``, version 2).

    Parameters
    ----------
    model : Kriging
        A fitted model.
    path : str or pathlib.Path
        File to write (overwritten).
    """
    Path(path).write_text(json.dumps(kriging_to_dict(model), indent=1))


def load_json(cls, path):
    """Read a model written by :func:`save_json`.

    Parameters
    ----------
    cls : type
        The estimator class to build.
    path : str or pathlib.Path
        The JSON file.

    Returns
    -------
    Kriging
        The fitted model; InputError (one line) for a missing, malformed or foreign file.
    """
    from ..validation import read_text_file

    p = Path(path)
    text = read_text_file(p, "Kriging model file")
    try:
        d = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"Kriging model file {str(p)!r} is not valid JSON: {exc.msg} at line {exc.lineno}"
        ) from None
    except RecursionError:
        raise InputError(f"Kriging model file {str(p)!r} is not valid JSON: nested too deeply") from None
    return kriging_from_dict(cls, d)
