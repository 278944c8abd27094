"""Maps of the quantification indices over the design space, after the paper's Fig. 10 (surrogate response) and
Fig. 11 (surrogate RMSE, the square root of Eq. (13)).

Reference: Ye, Shi, Poveda-Reyes & Hecht, J. Zhejiang Univ. Sci. A, Sec. 4.2, Figs. 10 and 11: inputs
x = [L_f, v] (wheel flat length 0-40 mm, speed 30-90 km/h).

The functions take any fitted surrogate with ``predict(X, return_std=True)`` (e.g.
:class:`trackdamage.surrogate.Kriging`) and the training samples, and return a :class:`matplotlib.figure.Figure`
drawn on the Agg canvas (no pyplot state, no display needed). :func:`save_figure` writes PNG/PDF/SVG.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..errors import InputError

FLAT_COLUMN = "flat_length_mm"
SPEED_COLUMN = "speed_kmh"

#: Axis labels with units (edges of the program: mm and km/h).
FLAT_LABEL = "Wheel flat length $L_f$ (mm)"
SPEED_LABEL = "Vehicle speed $v$ (km/h)"

_INDEX_LABELS = {
    "q_TS": r"$q_\mathrm{TS}$ (track settlement, relative)",
    "q_TCF": r"$q_\mathrm{TCF}$ (component fatigue, relative)",
    "q_AW": r"$q_\mathrm{AW}$ (abrasive wear, relative)",
    "q_RCF": r"$q_\mathrm{RCF}$ (RCF damage, $10^{-5}$/axle)",
}


def index_label(name: str) -> str:
    """Colour-bar label for an index name (falls back to the name itself).

    Parameters
    ----------
    name : str
        Index name.

    Returns
    -------
    str
    """
    return _INDEX_LABELS.get(name, name)


def _model_frame(model, flat, speed) -> pd.DataFrame | np.ndarray:
    """Inputs for ``model.predict`` in the model's own column order (by name when it was fitted on a DataFrame)."""
    names = getattr(model, "feature_names_in_", None)
    if names is not None:
        names = [str(n) for n in names]
        if set(names) != {FLAT_COLUMN, SPEED_COLUMN}:
            raise InputError(
                f"the surrogate's inputs are {names}; a map needs inputs named {FLAT_COLUMN} and {SPEED_COLUMN}"
            )
        return pd.DataFrame({FLAT_COLUMN: flat, SPEED_COLUMN: speed})[names]
    return np.column_stack([flat, speed])


def prediction_grid(model, flat_range=(0.0, 40.0), speed_range=(30.0, 90.0), n: int = 81):
    """Predict on an ``n x n`` grid; returns ``(L, V, mean, rmse)``, each of shape (n, n) (rows = speed).

    Parameters
    ----------
    model : Kriging
        A fitted surrogate on flat length [mm] and speed [km/h].
    flat_range : tuple of float, optional
        Flat lengths [mm].
    speed_range : tuple of float, optional
        Speeds [km/h].
    n : int, optional
        Grid points per axis, >= 2.

    Returns
    -------
    tuple of numpy.ndarray
        L [mm], V [km/h], mean and RMSE (unit of the index).
    """
    if int(n) < 2:
        raise InputError(f"grid size n must be >= 2, got {n!r}")
    flats = np.linspace(float(flat_range[0]), float(flat_range[1]), int(n))
    speeds = np.linspace(float(speed_range[0]), float(speed_range[1]), int(n))
    L, V = np.meshgrid(flats, speeds)
    mean, std = model.predict(_model_frame(model, L.ravel(), V.ravel()), return_std=True)
    return L, V, np.asarray(mean, dtype=float).reshape(L.shape), np.asarray(std, dtype=float).reshape(L.shape)


def _samples_xy(samples) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(samples, pd.DataFrame):
        missing = [c for c in (FLAT_COLUMN, SPEED_COLUMN) if c not in samples.columns]
        if missing:
            raise InputError(f"samples lack column(s): {', '.join(missing)}")
        return samples[FLAT_COLUMN].to_numpy(dtype=float), samples[SPEED_COLUMN].to_numpy(dtype=float)
    arr = np.asarray(samples, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InputError(f"samples must be a DataFrame or an (n, 2) array of [flat_length_mm, speed_kmh], got {arr.shape}")
    return arr[:, 0], arr[:, 1]


def _box(samples_x, samples_y, flat_range, speed_range):
    fr = flat_range if flat_range is not None else (float(np.min(samples_x)), float(np.max(samples_x)))
    sr = speed_range if speed_range is not None else (float(np.min(samples_y)), float(np.max(samples_y)))
    return fr, sr


def _new_figure(figsize) -> tuple[Figure, object]:
    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot(1, 1, 1)


def _decorate(ax, sx, sy, sample_label, title):
    ax.scatter(sx, sy, s=22, c="k", edgecolors="white", linewidths=0.8, zorder=3, clip_on=False)
    ax.set_xlabel(FLAT_LABEL)
    ax.set_ylabel(SPEED_LABEL)
    subtitle = f"dots: {len(sx)} {sample_label}" if sample_label else ""
    ax.set_title(title + (f"\n{subtitle}" if subtitle else ""), fontsize=10)


def index_map_figure(
    model,
    samples,
    index_name: str,
    *,
    flat_range=None,
    speed_range=None,
    n: int = 81,
    levels: int = 14,
    title: str | None = None,
    sample_label: str = "simulated runs",
    figsize=(6.4, 4.8),
) -> Figure:
    """Fig. 10-style map: the surrogate's prediction of ``index_name`` over flat length x speed.

    Filled contours with labelled iso-lines, a colour bar, and the training samples as dots. The box defaults to the
    samples' range (the paper's 0-40 mm x 30-90 km/h for Table B1).

    Parameters
    ----------
    model : Kriging
        A fitted surrogate on flat length [mm] and speed [km/h].
    samples : pandas.DataFrame or None
        Training samples drawn as dots (flat length in mm, speed in km/h).
    index_name : str
        Name of the predicted index.
    flat_range, speed_range : tuple of float, optional
        Box of the map: flat length [mm] and speed [km/h]; default the model's training box.
    n : int, optional
        Grid points per axis.
    levels : int, optional
        Number of contour levels.
    title : str, optional
        Figure title.
    sample_label : str, optional
        Legend label of the samples.
    figsize : tuple of float, optional
        Figure size [inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    sx, sy = _samples_xy(samples)
    fr, sr = _box(sx, sy, flat_range, speed_range)
    L, V, mean, _ = prediction_grid(model, fr, sr, n)
    fig, ax = _new_figure(figsize)
    filled = ax.contourf(L, V, mean, levels=levels, cmap="viridis")
    lines = ax.contour(L, V, mean, levels=filled.levels[::2], colors="white", linewidths=0.6, alpha=0.8)
    ax.clabel(lines, fmt="%.3g", fontsize=7, colors="white")
    cbar = fig.colorbar(filled, ax=ax)
    cbar.set_label(index_label(index_name))
    _decorate(ax, sx, sy, sample_label, title if title is not None else f"Kriging surrogate of {index_name}")
    return fig


def rmse_map_figure(
    model,
    samples,
    index_name: str,
    *,
    flat_range=None,
    speed_range=None,
    n: int = 81,
    levels: int = 14,
    title: str | None = None,
    sample_label: str = "simulated runs",
    figsize=(6.4, 4.8),
) -> Figure:
    """Fig. 11-style map: the surrogate's RMSE (square root of the Kriging MSE, paper Eq. (13)) over the design box.

    The RMSE vanishes at the training samples of an interpolating Kriging model and grows towards edges and corners.
    For a noisy model (``noise_variance_`` > 0, e.g. fitted to replicate means) it is the RMSE of the mean surface: no
    longer zero at the samples, and the title says so.

    Parameters
    ----------
    model, samples, index_name, flat_range, speed_range, n, levels, title, sample_label, figsize
        As in :func:`index_map_figure` (units there); the default title names the Eq. (13) RMSE or the mean surface.

    Returns
    -------
    matplotlib.figure.Figure
    """
    sx, sy = _samples_xy(samples)
    fr, sr = _box(sx, sy, flat_range, speed_range)
    L, V, _, rmse = prediction_grid(model, fr, sr, n)
    fig, ax = _new_figure(figsize)
    top = float(np.max(rmse))
    lv = np.linspace(0.0, top, levels + 1) if top > 0 else levels
    filled = ax.contourf(L, V, rmse, levels=lv, cmap="magma")
    cbar = fig.colorbar(filled, ax=ax)
    cbar.set_label(f"RMSE of {index_name} (same unit as {index_name})")
    noisy = bool(np.any(np.asarray(getattr(model, "noise_variance_", 0.0)) > 0))
    default = (f"Kriging RMSE of the mean surface of {index_name} (noisy samples)" if noisy
               else f"Kriging RMSE of {index_name} (Eq. 13)")
    _decorate(ax, sx, sy, sample_label, title if title is not None else default)
    return fig


def save_figure(fig: Figure, path, dpi: int = 150) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix: .png, .pdf, .svg); returns the path.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or pathlib.Path
        The image file.
    dpi : int, optional
        Resolution [dots per inch].

    Returns
    -------
    pathlib.Path
    """
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(p, dpi=dpi)
    except OSError as exc:
        raise InputError(f"cannot write figure {str(p)!r}: {exc.strerror}") from None
    return p
