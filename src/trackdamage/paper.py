"""Reproduce the paper's surrogate study from its published data: Table B1 -> indices -> Kriging -> maps.

Reference: Ye, Shi, Poveda-Reyes & Hecht, *Quantification of the influence of rolling stock failures on track
deterioration*, J. Zhejiang Univ. Sci. A: Appendix B (Table B1), Sec. 4.1 (indices, Eqs. 14, 16-18), Sec. 3.2 and
4.2 (Kriging with x = [L_f, v], theta, Figs. 10 and 11).

:func:`run_paper` writes, under ``out_dir``:

* ``summary.json`` -- the fitted theta, likelihood, leave-one-out errors and condition numbers per index and mode, and
  the headline numbers (see docs/paper-pipeline.md for the schema);
* ``models/<index>-<mode>.json`` -- each fitted Kriging model (schema ``trackdamage.kriging``);
* ``fig10-<index>.png`` and ``fig11-<index>.png`` -- the surrogate map and its RMSE map (from the DACE-mode model).

The helpers :func:`read_samples_csv` and :func:`samples_to_inputs` serve the ``fit``/``predict`` commands.
"""

from __future__ import annotations

import io
import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from . import __version__
from .damage.indices import INDEX_NAMES, PAPER_BASELINE, quantification_indices
from .data import PAPER_CITATION, load_table_b1
from .errors import InputError

#: Inputs of the paper's surrogate, in its order x = [L_f, v] (Sec. 4.2).
INPUT_COLUMNS = ("flat_length_mm", "speed_kmh")

#: Column order of the design matrix in the fits. The DACE ``boxmin`` search is not invariant to the column order
#: (its step factors 2^(1/4), 2^(1/2) go to the first and second input), and the paper's theta values are reproduced
#: exactly when speed is the FIRST column, as Table B1 is laid out (found by the surrogate's author, see
#: :mod:`trackdamage.surrogate.dace`); the paper's theta are then listed as [theta_v, theta_Lf].
FIT_COLUMNS = ("speed_kmh", "flat_length_mm")

#: The design box of Table B1.
DESIGN_BOX = {"flat_length_mm": (0.0, 40.0), "speed_kmh": (30.0, 90.0)}

#: What the paper states (Sec. 4.2) -- for comparison in the summary, not used in any computation.
PAPER_STATEMENTS = {
    # Sec. 4.2 prints [1.25, 1.25], [0.625, 1.25], [1.25, 1.25], [2.5, 1.7678]; assigned to inputs in the order
    # [v, L_f] that reproduces them (see FIT_COLUMNS)
    "theta": {
        "q_TS": {"speed_kmh": 1.25, "flat_length_mm": 1.25},
        "q_TCF": {"speed_kmh": 0.625, "flat_length_mm": 1.25},
        "q_AW": {"speed_kmh": 1.25, "flat_length_mm": 1.25},
        "q_RCF": {"speed_kmh": 2.5, "flat_length_mm": 1.7678},
    },
    "q_TS_40mm_90kmh": {"value": 35, "wording": "about 35 times"},
    "q_TCF_40mm_90kmh": {"value": 250, "wording": "higher than 250 times"},
    "q_AW_40mm_90kmh": {"value": 400, "wording": "higher than 400 times"},
    "q_RCF_max": {"value": 10, "flat_length_mm": 35, "wording": "maximum of about 10 near 35 mm, at high speed"},
}

MODES = ("dace", "ml")


# ----------------------------------------------------------------------------------------------------------------
# CSV samples (for `trackdamage fit`)
# ----------------------------------------------------------------------------------------------------------------


def read_samples_csv(path, columns: Sequence[str]) -> pd.DataFrame:
    """Read a CSV (``#`` comment lines allowed) and return the named ``columns`` as floats.

    Raises InputError (one line, naming the problem) for a missing/unreadable/malformed file, missing columns, a
    missing or non-numeric value (naming data row and column; data rows count from 1 after the header).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.
    columns : sequence of str
        Column names to return.

    Returns
    -------
    pandas.DataFrame
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"cannot read CSV {str(p)!r}: no such file")
    from .validation import read_text_file

    text = read_text_file(p, "CSV")
    try:
        table = pd.read_csv(io.StringIO(text), comment="#", skipinitialspace=True)
    except pd.errors.EmptyDataError:
        raise InputError(f"CSV {str(p)!r} is empty") from None
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise InputError(f"malformed CSV {str(p)!r}: {first}") from None
    except OSError as exc:
        raise InputError(f"cannot read CSV {str(p)!r}: {exc.strerror}") from None
    table.columns = [str(c).strip() for c in table.columns]
    columns = [str(c).strip() for c in columns]
    if not columns or any(not c for c in columns):
        raise InputError(f"empty column name in {columns!r}")
    dup = sorted({c for c in columns if columns.count(c) > 1})
    if dup:
        raise InputError(f"column(s) named more than once: {', '.join(dup)}")
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise InputError(
            f"CSV {str(p)!r} lacks column(s): {', '.join(missing)} (it has: {', '.join(map(str, table.columns))})"
        )
    if len(table) == 0:
        raise InputError(f"CSV {str(p)!r} has a header but no data rows")
    out = pd.DataFrame(index=table.index)
    for c in columns:
        values = pd.to_numeric(table[c], errors="coerce")
        bad = values.isna() | ~np.isfinite(values.to_numpy(dtype=float))
        if bad.any():
            i = int(np.flatnonzero(bad.to_numpy())[0])
            raw = table[c].iloc[i]
            what = "is missing (empty or NaN)" if pd.isna(raw) else f"{str(raw)!r} is not a finite number"
            raise InputError(f"CSV {str(p)!r}: data row {i + 1}, column {c}: value {what}")
        out[c] = values.astype(float)
    return out


def check_unique_points(X: pd.DataFrame) -> None:
    """Raise InputError naming the first two data rows (from 1) that hold the same input point.

    Parameters
    ----------
    X : pandas.DataFrame
        Input points, one per row.
    """
    dup = X.duplicated(keep=False)
    if dup.any():
        rows = np.flatnonzero(dup.to_numpy())
        first = X.iloc[rows[0]]
        same = [int(r) for r in rows if (X.iloc[r] == first).all()]
        point = ", ".join(f"{c}={first[c]:g}" for c in X.columns)
        raise InputError(f"duplicate points: data rows {same[0] + 1} and {same[1] + 1} are both ({point})")


def samples_to_inputs(model, flat_length_mm: float, speed_kmh: float) -> pd.DataFrame:
    """One-row input frame for a model fitted on inputs named ``flat_length_mm`` and ``speed_kmh``.

    Parameters
    ----------
    model : Kriging
        A fitted surrogate.
    flat_length_mm : float
        Flat length [mm].
    speed_kmh : float
        Vehicle speed [km/h].

    Returns
    -------
    pandas.DataFrame
    """
    names = getattr(model, "feature_names_in_", None)
    if names is None:
        raise InputError(
            "the model has no input names; --flat-length/--speed need a model fitted on columns "
            "flat_length_mm and speed_kmh"
        )
    names = [str(n) for n in names]
    if set(names) != set(INPUT_COLUMNS) or len(names) != 2:
        raise InputError(
            f"the model's inputs are {', '.join(names)}; --flat-length/--speed map onto inputs named "
            "flat_length_mm and speed_kmh only"
        )
    row = {"flat_length_mm": float(flat_length_mm), "speed_kmh": float(speed_kmh)}
    return pd.DataFrame({n: [row[n]] for n in names})


def outside_box(model, X: pd.DataFrame) -> list[str]:
    """Describe each input of the single row ``X`` that lies outside the model's training box (empty if inside).

    Parameters
    ----------
    model : Kriging
        A fitted surrogate.
    X : pandas.DataFrame
        One input row (flat length in mm, speed in km/h).

    Returns
    -------
    list of str
    """
    bounds = np.asarray(getattr(model, "bounds_"), dtype=float)
    names = [str(n) for n in getattr(model, "feature_names_in_", X.columns)]
    out = []
    for j, name in enumerate(names):
        v = float(X[name].iloc[0])
        lo, hi = bounds[0, j], bounds[1, j]
        if v < lo or v > hi:
            out.append(f"{name}={v:g} not in [{lo:g}, {hi:g}]")
    return out


# ----------------------------------------------------------------------------------------------------------------
# the paper pipeline
# ----------------------------------------------------------------------------------------------------------------


def model_report(model) -> dict:
    """The per-model entry of ``summary.json``: theta by input name (DACE's normalised-input convention),
    log-likelihood, leave-one-out errors and condition number of R. Shared by ``trackdamage paper`` and the campaign
    report so both write the same schema; a LOO that cannot be computed is reported as ``{"error": ...}``.

    Parameters
    ----------
    model : Kriging
        A fitted surrogate.

    Returns
    -------
    dict
    """
    names = [str(n) for n in getattr(model, "feature_names_in_", [])]
    try:
        loo = {k: float(v) for k, v in dict(model.loo()).items() if np.ndim(v) == 0}
    except Exception as exc:  # e.g. as many runs as regression terms: LOO undefined
        loo = {"error": f"{type(exc).__name__}: {exc}"}
    return {
        "theta": {n: float(t) for n, t in zip(names, np.ravel(model.theta_))},
        "log_likelihood": float(model.log_likelihood_),
        "loo": loo,
        "condition_number": float(model.condition_number_),
    }


def _predict_at(model, flat: float, speed: float) -> tuple[float, float]:
    mean, std = model.predict(samples_to_inputs(model, flat, speed), return_std=True)
    return float(np.asarray(mean).ravel()[0]), float(np.asarray(std).ravel()[0])


def maximise_over_box(model, box=DESIGN_BOX, n_flat: int = 81, n_speed: int = 61) -> dict:
    """Maximum of the surrogate's prediction over the design box: fine grid, then bounded local refinement.

    Grid spacing 0.5 mm x 1 km/h by default; the best grid point seeds an L-BFGS-B search inside the box (the
    refined point is kept only if it is at least as high). Returns ``{"value", "flat_length_mm", "speed_kmh"}``.

    Parameters
    ----------
    model : Kriging
        A fitted surrogate.
    box : dict, optional
        Design box: input name -> (low, high), flat length in mm and speed in km/h.
    n_flat, n_speed : int, optional
        Grid points along flat length and speed.

    Returns
    -------
    dict
    """
    from scipy.optimize import minimize

    (l0, l1), (v0, v1) = box["flat_length_mm"], box["speed_kmh"]
    L, V = np.meshgrid(np.linspace(l0, l1, n_flat), np.linspace(v0, v1, n_speed))
    names = [str(n) for n in model.feature_names_in_]
    cols = {"flat_length_mm": L.ravel(), "speed_kmh": V.ravel()}
    pred = np.asarray(model.predict(pd.DataFrame({n: cols[n] for n in names})), dtype=float)
    k = int(np.argmax(pred))
    best = (float(pred[k]), float(L.ravel()[k]), float(V.ravel()[k]))
    # refine in scaled coordinates so both inputs move comparably
    span = np.array([l1 - l0, v1 - v0])
    lo = np.array([l0, v0])

    def neg(u):
        x = lo + u * span
        return -_predict_at(model, x[0], x[1])[0]

    u0 = (np.array([best[1], best[2]]) - lo) / span
    res = minimize(neg, u0, method="L-BFGS-B", bounds=[(0.0, 1.0), (0.0, 1.0)])
    if res.success or np.isfinite(res.fun):
        x = lo + np.clip(res.x, 0, 1) * span
        value = -float(res.fun)
        if value >= best[0]:
            best = (value, float(x[0]), float(x[1]))
    return {"value": best[0], "flat_length_mm": best[1], "speed_kmh": best[2]}


def _check_modes(modes) -> tuple[str, ...]:
    if isinstance(modes, str):
        modes = [m.strip() for m in modes.split(",") if m.strip()]
    modes = tuple(modes)
    if not modes:
        raise InputError("modes must name at least one of: dace, ml")
    unknown = [m for m in modes if m not in MODES]
    if unknown:
        raise InputError(f"unknown mode(s) {', '.join(map(repr, unknown))}; expected dace and/or ml")
    if len(set(modes)) != len(modes):
        raise InputError(f"mode named more than once in {modes!r}")
    return modes


def run_paper(out_dir="paper-out", modes: Sequence[str] = MODES, figures: bool = True) -> dict:
    """Fit the paper's four Kriging surrogates to Table B1 and write models, figures and ``summary.json``.

    Parameters
    ----------
    out_dir : path
        Output directory (created if needed).
    modes : sequence of "dace" / "ml"
        How theta is found (see :class:`trackdamage.surrogate.Kriging`). The headline numbers and the figures use
        the DACE-mode models when "dace" is among the modes, else the first mode.
    figures : bool
        Write the Fig. 10/11-style PNGs (default True).

    Returns
    -------
    dict
        The summary written to ``summary.json`` (schema in docs/paper-pipeline.md).
    """
    from .surrogate import Kriging

    modes = _check_modes(modes)
    out = Path(out_dir)
    try:
        (out / "models").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create output directory {str(out)!r}: {exc.strerror}") from None

    table = quantification_indices(load_table_b1(), baseline=PAPER_BASELINE)
    X = table[list(FIT_COLUMNS)].astype(float)
    head_mode = "dace" if "dace" in modes else modes[0]

    indices: dict = {}
    head_models: dict = {}
    files: list[str] = []
    for name in INDEX_NAMES:
        indices[name] = {}
        for mode in modes:
            model = Kriging(regression="constant", correlation="gauss", mode=mode, log_response=False)
            model.fit(X, table[name])
            rel = f"models/{name}-{mode}.json"
            model.save_json(out / rel)
            files.append(rel)
            indices[name][mode] = model_report(model)
            if mode == head_mode:
                head_models[name] = model
        if figures:
            from .plots.maps import index_map_figure, rmse_map_figure, save_figure

            hm = head_models[name]
            theta = ", ".join(f"{n} {t:.3g}" for n, t in zip(hm.feature_names_in_, hm.theta_))
            fig = index_map_figure(
                head_models[name], X, name, title=f"{name}: Kriging ({head_mode}; theta: {theta})",
                sample_label="simulated runs (paper, Table B1)",
            )
            save_figure(fig, out / f"fig10-{name}.png")
            fig = rmse_map_figure(
                head_models[name], X, name, title=f"{name}: Kriging RMSE, Eq. (13) ({head_mode})",
                sample_label="simulated runs (paper, Table B1)",
            )
            save_figure(fig, out / f"fig11-{name}.png")
            files += [f"fig10-{name}.png", f"fig11-{name}.png"]

    def corner(name):
        value, rmse = _predict_at(head_models[name], 40.0, 90.0)
        return value, rmse

    headline = {}
    for name in ("q_TS", "q_TCF", "q_AW"):
        value, rmse = corner(name)
        headline[f"{name}_40mm_90kmh"] = value
        headline[f"{name}_40mm_90kmh_rmse"] = rmse
    headline["q_RCF_max"] = maximise_over_box(head_models["q_RCF"])
    headline["mode"] = head_mode

    corner_row = table[(table.flat_length_mm == 40) & (table.speed_kmh == 90)].iloc[0]
    top = table.loc[table.q_RCF.idxmax()]
    summary = {
        "source": f"{PAPER_CITATION} (packaged as trackdamage/data/table_b1.csv)",
        "software": {"trackdamage": __version__},
        "inputs": list(INPUT_COLUMNS),
        "fit_column_order": list(FIT_COLUMNS),
        "design_box": {k: list(v) for k, v in DESIGN_BOX.items()},
        "baseline": dict(PAPER_BASELINE),
        "n_runs": int(len(table)),
        "surrogate": {"regression": "constant", "correlation": "gauss", "log_response": False, "modes": list(modes)},
        "indices": indices,
        "headline": headline,
        "table_b1": {
            "q_TS_40mm_90kmh": float(corner_row.q_TS),
            "q_TCF_40mm_90kmh": float(corner_row.q_TCF),
            "q_AW_40mm_90kmh": float(corner_row.q_AW),
            "q_RCF_max": {
                "value": float(top.q_RCF),
                "flat_length_mm": float(top.flat_length_mm),
                "speed_kmh": float(top.speed_kmh),
            },
        },
        "paper": PAPER_STATEMENTS,
        "files": ["summary.json", *files],
    }
    _check_json(summary)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _check_json(obj) -> None:
    """Refuse NaN/inf in the summary (JSON has no such numbers)."""
    if isinstance(obj, dict):
        for v in obj.values():
            _check_json(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            _check_json(v)
    elif isinstance(obj, float) and not math.isfinite(obj):
        raise InputError(f"summary holds a non-finite number {obj!r}")


__all__ = ["run_paper", "read_samples_csv", "check_unique_points", "samples_to_inputs", "outside_box",
           "maximise_over_box", "model_report", "INPUT_COLUMNS", "FIT_COLUMNS", "DESIGN_BOX", "PAPER_STATEMENTS"]
