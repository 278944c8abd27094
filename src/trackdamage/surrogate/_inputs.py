"""Input checks of the Kriging estimator: numbers, shapes, finiteness and duplicate training points.

Each check turns a malformed argument into a one-line :class:`~trackdamage.errors.InputError` naming the value
(scikit-learn's ``check_array`` conventions: ``X`` is 2-D (n_samples, n_features), ``y`` is 1-D (n_samples,);
pandas objects are accepted and their column names kept).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError


def _number_array(value, name: str) -> np.ndarray:
    """``value`` as a float array, or InputError naming the parameter (a string, a ragged list, ...)."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number or a list of numbers, got {value!r}"[:200]) from None


def _as_matrix(X, name: str):
    """``X`` as a C-ordered float (n, m) array and its column names (a DataFrame's, else None)."""
    names = None
    if hasattr(X, "columns") and hasattr(X, "to_numpy"):
        names = [str(c) for c in X.columns]
        X = X.to_numpy()
    try:
        A = np.ascontiguousarray(X, dtype=float)  # C order: same sums (mean/std) whatever the source layout
    except (TypeError, ValueError):
        raise InputError(f"{name} must be numeric") from None
    if A.ndim == 1:
        raise InputError(f"{name} must be 2-D (n_samples, n_features), got shape {A.shape}; "
                         "reshape a single feature with X.reshape(-1, 1)")
    if A.ndim != 2 or A.shape[0] == 0 or A.shape[1] == 0:
        raise InputError(f"{name} must be a non-empty 2-D array (n_samples, n_features), got shape {A.shape}")
    return A, names


def _as_vector(y, name: str) -> np.ndarray:
    """``y`` as a C-ordered float (n,) array; an (n, 1) column is flattened."""
    if hasattr(y, "to_numpy"):
        y = y.to_numpy()
    try:
        a = np.ascontiguousarray(y, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be numeric") from None
    if a.ndim == 2 and a.shape[1] == 1:
        a = a[:, 0]
    if a.ndim != 1:
        raise InputError(f"{name} must be 1-D (n_samples,), got shape {a.shape}")
    return a


def _check_finite(A: np.ndarray, name: str) -> None:
    """InputError naming the first non-finite entry of the 2-D array ``A``."""
    bad = np.argwhere(~np.isfinite(A))
    if bad.size:
        i, j = bad[0]
        where = f"{name}[{i}]" if A.shape[1] == 1 else f"{name}[{i}, {j}]"
        raise InputError(f"{where} = {A[i, j]!r} is not finite (row {i})")


def _check_duplicates(X: np.ndarray) -> None:
    """InputError naming the first two equal rows of ``X`` (an interpolating model's R would be singular)."""
    _, first, inverse, counts = np.unique(X, axis=0, return_index=True, return_inverse=True, return_counts=True)
    if np.any(counts > 1):
        k = int(np.flatnonzero(counts > 1)[0])
        rows = np.flatnonzero(inverse.ravel() == k)
        raise InputError(f"duplicate training points: rows {rows[0]} and {rows[1]} are both {X[rows[0]].tolist()}")


def _check_noise_variance(noise_variance, n: int) -> np.ndarray:
    """The per-point noise variances τ² (units of y squared) as an (n,) array, finite and >= 0."""
    tau2 = _as_vector(noise_variance, "noise_variance")
    if tau2.shape[0] != n:
        raise InputError(f"noise_variance has {tau2.shape[0]} values for {n} training points")
    _check_finite(tau2[:, None], "noise_variance")
    bad = np.flatnonzero(tau2 < 0)
    if bad.size:
        raise InputError(f"noise_variance[{bad[0]}] = {tau2[bad[0]]!r} is negative (a variance is >= 0)")
    return tau2
