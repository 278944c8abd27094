"""After the runs: indices vs the baseline, one Kriging surrogate per index, Fig. 10/11-style maps, summary.json.

Ye et al. (2021), Section 3.3 Steps 5-6 and Section 4.2: the indices q_TS, q_TCF, q_AW, q_RCF (Eqs. 14, 16-18) are
computed from the campaign table by :mod:`trackdamage.damage.indices`; a Kriging surrogate (Eqs. 6-13) is fitted per
index over the numeric design inputs by :class:`trackdamage.surrogate.Kriging`; Fig. 10 is the predicted index over the
design space, Fig. 11 the RMSE, the square root of the Kriging MSE (Eq. 13).

With ``replicates > 1`` the indices are means over the replicates and each carries the variance of its own mean
(``q_*_noise_var``, :func:`trackdamage.campaign.table.add_index_uncertainty`); the ``ml`` surrogates are then
noisy Kriging models fitted with that per-point noise variance (``Kriging.fit(..., noise_variance=...)``) and the
maps and headline use them: the surrogate smooths the seed-to-seed scatter instead of interpolating it, and Fig. 11
shows the RMSE of the mean surface. ``dace`` surrogates stay the interpolating DACE model (DACE has no noise model).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .config import CampaignConfig
from .store import write_json_atomic
from .table import add_indices

def table_with_indices(table: pd.DataFrame, cfg: CampaignConfig, engine_version: str) -> pd.DataFrame:
    """The table with q_TS, q_TCF, q_AW, q_RCF relative to the campaign's baseline run (NaN where not computable).

    Parameters
    ----------
    table, cfg, engine_version
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.

    Returns
    -------
    pandas.DataFrame
    """
    bid = cfg.baseline_run().run_id(engine_version)
    return add_indices(table, bid)


def index_reasons(table: pd.DataFrame) -> dict[str, str]:
    """``{index: why it is NaN (in every row or in some)}`` of a table made by :func:`table_with_indices`.

    Parameters
    ----------
    table : pandas.DataFrame
        The campaign table, one row per design point (summary keys in their schema units).

    Returns
    -------
    dict
    """
    return dict(table.attrs.get("index_reasons") or {})


class ConstantResponse(str):
    """Stands for the surrogate of an index that takes one value in every run (e.g. q_RCF = 0 below the RCF onset):
    it is known exactly, so the adaptive design counts its error as zero."""


class NotComputable(ConstantResponse):
    """Stands for the surrogate of an index that cannot be computed in any run (e.g. q_AW when the baseline has no
    wear): there is nothing to fit, and the adaptive design leaves it out of its stopping criterion."""


def noisy_mode(cfg: CampaignConfig) -> bool:
    """Whether the campaign's ml surrogates carry the replicate noise (replicates > 1 and "ml" among the modes).

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.

    Returns
    -------
    bool
    """
    return cfg.replicates > 1 and "ml" in cfg.surrogate.modes


def head_mode(cfg: CampaignConfig) -> str:
    """The mode of the maps, headline and adaptive design: ml when it carries the replicate noise, else dace if
    listed, else the first mode.

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.

    Returns
    -------
    str
    """
    modes = cfg.surrogate.modes
    if noisy_mode(cfg):
        return "ml"
    return "dace" if "dace" in modes else modes[0]


def fit_surrogates(
    table: pd.DataFrame,
    inputs: tuple[str, ...],
    indices: tuple[str, ...],
    options: dict[str, Any] | None = None,
    mode: str | None = None,
    noise: bool = False,
    reasons: dict[str, str] | None = None,
) -> dict[str, Any]:
    """One fitted :class:`~trackdamage.surrogate.Kriging` per index over ``inputs`` (done rows only).

    Returns ``{index: model}``; an index that cannot be fitted (too few runs, a constant response) maps to the error
    message instead of a model. ``mode`` ("dace" | "ml") overrides ``options["mode"]``. ``noise``: fit with the
    per-point noise variance column ``<index>_noise_var`` (replicated campaigns; ml mode only). ``reasons``
    (:func:`index_reasons`): an index that is NaN in every finished run is skipped with its reason.

    Parameters
    ----------
    table : pandas.DataFrame
        The campaign table, one row per design point (summary keys in their schema units).
    inputs : tuple of str
        Input columns.
    indices : tuple of str
        Index columns to fit.
    options : dict, optional
        Kriging options.
    mode : str, optional
        Fitting mode (``"dace"`` or ``"ml"``).
    noise : bool, optional
        Fit the replicate noise.
    reasons : dict, optional
        Why an index is NaN (:func:`index_reasons`).

    Returns
    -------
    dict
    """
    from ..surrogate import Kriging

    opts = dict(options or {})
    if mode is not None:
        opts["mode"] = mode
    if opts.get("mode") == "dace":
        opts.pop("noise", None)  # [surrogate.options] noise applies to ml fits: DACE has no noise model
    done = table[(table["status"] == "done")]
    X = done[list(inputs)].astype(float)
    models: dict[str, Any] = {}
    for q in indices:
        if q not in done.columns:
            models[q] = f"{q} not in the table"
            continue
        y = done[q].to_numpy(dtype=float)
        ok = np.isfinite(y)
        if not ok.any() and (reasons or {}).get(q):
            models[q] = NotComputable(f"{q} cannot be computed: {reasons[q]}")
            continue
        if ok.sum() >= 1 and np.ptp(y[ok]) == 0.0:
            models[q] = ConstantResponse(f"{q} is {y[ok][0]:g} in every finished run: nothing to fit")
            continue
        if ok.sum() < len(inputs) + 2:
            models[q] = f"{int(ok.sum())} finished runs with {q}: too few for a surrogate over {len(inputs)} inputs"
            continue
        nv = None
        if noise and opts.get("mode", "ml") == "ml" and f"{q}_noise_var" in done.columns:
            nv = done[f"{q}_noise_var"].to_numpy(dtype=float)[ok]
            nv = np.where(np.isfinite(nv), nv, 0.0)
        try:
            models[q] = Kriging(**opts).fit(X[ok].reset_index(drop=True), y[ok], noise_variance=nv)
        except Exception as exc:  # a failed fit is reported, not fatal: the table is already written
            models[q] = f"{type(exc).__name__}: {exc}"
    return models


def map_axes(cfg: CampaignConfig, inputs: tuple[str, ...], n: int) -> list[np.ndarray]:
    """Grid values of each input over its range, ``n`` per axis.

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.
    inputs : tuple of str
        Input names.
    n : int
        Points per axis.

    Returns
    -------
    list of numpy.ndarray
        In the inputs' units.
    """
    return [np.linspace(*cfg.vary[a].bounds, n) for a in inputs]


def predict_map(model: Any, axes_values: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Mean and RMSE (sqrt of the Kriging MSE, Eq. 13) on the tensor grid of ``axes_values`` (ij indexing).

    Parameters
    ----------
    model : Kriging
        A fitted surrogate.
    axes_values : list of numpy.ndarray
        Grid values per input, in the inputs' units.

    Returns
    -------
    tuple of numpy.ndarray
        Mean and RMSE (the index's unit).
    """
    mesh = np.meshgrid(*axes_values, indexing="ij")
    X = np.column_stack([m.ravel() for m in mesh])  # columns in the order the model was fitted with
    mean, std = model.predict(X, return_std=True)
    shape = mesh[0].shape
    return np.asarray(mean, float).reshape(shape), np.asarray(std, float).reshape(shape)


def headline(table: pd.DataFrame, models: dict[str, Any], cfg: CampaignConfig) -> tuple[dict, dict]:
    """The paper's headline numbers (Section 4.2) from our surrogates and from our simulated table.

    Returns ``(headline, table_values)`` with the keys of ``trackdamage paper``'s summary: ``q_TS_40mm_90kmh`` (and
    ``_rmse``), ``q_TCF_...``, ``q_AW_...`` where the design box holds 40 mm x 90 km/h, and ``q_RCF_max`` (maximum
    of the surrogate over the design box, and the largest simulated value).

    Parameters
    ----------
    table, cfg
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    models : dict
        Fitted surrogate per index.

    Returns
    -------
    tuple of dict
    """
    from ..paper import maximise_over_box, samples_to_inputs

    head: dict[str, Any] = {}
    tab: dict[str, Any] = {}
    inputs = cfg.surrogate_inputs()
    paper_inputs = set(inputs) == {"speed_kmh", "flat_length_mm"} and len(inputs) == 2
    done = table[table["status"] == "done"]
    in_box = paper_inputs and all(
        cfg.vary[a].bounds[0] <= v <= cfg.vary[a].bounds[1] for a, v in (("flat_length_mm", 40.0), ("speed_kmh", 90.0))
    )
    for q in ("q_TS", "q_TCF", "q_AW"):
        m = models.get(q)
        if in_box and m is not None and not isinstance(m, str):
            mean, std = m.predict(samples_to_inputs(m, 40.0, 90.0), return_std=True)
            head[f"{q}_40mm_90kmh"] = float(np.ravel(mean)[0])
            head[f"{q}_40mm_90kmh_rmse"] = float(np.ravel(std)[0])
        if {"speed_kmh", "flat_length_mm"} <= set(done.columns) and q in done:
            corner = done[np.isclose(done["speed_kmh"], 90.0) & np.isclose(done["flat_length_mm"], 40.0)]
            if not corner.empty and np.isfinite(corner[q].iloc[0]):
                tab[f"{q}_40mm_90kmh"] = float(corner[q].iloc[0])
    m = models.get("q_RCF")
    if paper_inputs and m is not None and not isinstance(m, str):
        box = {a: cfg.vary[a].bounds for a in ("flat_length_mm", "speed_kmh")}
        head["q_RCF_max"] = maximise_over_box(m, box=box)
    if "q_RCF" in done and done["q_RCF"].notna().any():
        i = done["q_RCF"].idxmax()
        tab["q_RCF_max"] = {"value": float(done.loc[i, "q_RCF"])}
        for a in ("flat_length_mm", "speed_kmh"):
            if a in done:
                tab["q_RCF_max"][a] = float(done.loc[i, a])
    return head, tab


def make_report(
    cfg: CampaignConfig,
    directory: str | Path,
    table: pd.DataFrame,
    engine_version: str,
    *,
    extra: dict[str, Any] | None = None,
    runs: pd.DataFrame | None = None,
) -> dict[str, Any]:
    """Fit the surrogates, draw the maps, write ``models/<index>-<mode>.json``, ``figures/`` and ``summary.json``.

    ``summary.json`` has the shape :func:`trackdamage.paper.run_paper` writes (source, software, inputs, design_box,
    baseline, n_runs, surrogate, indices[q][mode], headline, paper, files) with ``table_b1`` replaced by ``table``
    (the same numbers from our own runs) and a ``campaign`` section (design, counts, engine version).

    Parameters
    ----------
    cfg, directory, table, engine_version
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    extra : dict, optional
        Extra entries of summary.json.
    runs : pandas.DataFrame, optional
        The per-run table.

    Returns
    -------
    dict
        The summary.
    """
    from .. import __version__
    from ..paper import PAPER_STATEMENTS, model_report

    directory = Path(directory)
    inputs = cfg.surrogate_inputs()
    indices = cfg.surrogate.indices
    modes = cfg.surrogate.modes
    hmode = head_mode(cfg)
    noisy = noisy_mode(cfg)
    (directory / "models").mkdir(exist_ok=True)
    (directory / "figures").mkdir(exist_ok=True)
    counts = table["status"].value_counts()
    run_rows = table if runs is None else runs  # ``runs``: the per-run table (replicates), else one run per row
    run_counts = run_rows["status"].value_counts()
    files: list[str] = ["table.csv"] + (["runs.csv"] if runs is not None else [])
    entries: dict[str, dict[str, Any]] = {q: {} for q in indices}
    head_models: dict[str, Any] = {}
    reasons = index_reasons(table)
    for mode in modes:
        models = fit_surrogates(table, inputs, indices, cfg.surrogate.options, mode=mode,
                                noise=noisy, reasons=reasons) if inputs else {}
        for q in indices:
            model = models.get(q, "no numeric inputs")
            if isinstance(model, str):
                entries[q][mode] = {"error": model}
            else:
                entries[q][mode] = model_report(model)
                entries[q][mode]["noise"] = noise_report(model)
                rel = f"models/{q}-{mode}.json"
                try:
                    model.save_json(directory / rel)
                    files.append(rel)
                except Exception as exc:
                    entries[q][mode]["save_error"] = f"{type(exc).__name__}: {exc}"
            if mode == hmode:
                head_models[q] = model
    done = table[table["status"] == "done"]
    maps: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    axes_values = map_axes(cfg, inputs[:2], cfg.surrogate.map_points) if inputs else []
    if len(inputs) <= 2:
        for q, model in head_models.items():
            if not isinstance(model, str):
                try:
                    maps[q] = predict_map(model, axes_values)
                except Exception as exc:
                    entries[q][hmode]["map_error"] = f"{type(exc).__name__}: {exc}"
    if maps and len(inputs) == 2 and cfg.surrogate.figures:
        figs = draw_maps(directory / "figures", maps, axes_values, inputs, done)
        files += list(figs.values())
        if set(inputs) == {"speed_kmh", "flat_length_mm"}:
            files += list(draw_paper_maps(cfg, directory / "figures", head_models, done).values())
    head, tab = headline(table, head_models, cfg) if head_models else ({}, {})
    head["mode"] = hmode
    opts = dict(cfg.surrogate.options)
    summary: dict[str, Any] = {
        "source": f"trackdamage campaign {cfg.name!r}: our own simulations (engine {engine_version})",
        "software": {"trackdamage": __version__, "engine": engine_version},
        "inputs": _display_order(inputs),
        "fit_column_order": list(inputs),
        "design_box": {a: list(cfg.vary[a].bounds) for a in inputs},
        "baseline": dict(cfg.baseline),
        "n_runs": int(counts.get("done", 0)),
        "surrogate": {
            "regression": opts.get("regression", "constant"),
            "correlation": opts.get("correlation", "gauss"),
            "log_response": bool(opts.get("log_response", False)),
            "modes": list(modes),
            "noise": ("ml: per-point variance of each index's replicate mean (q_*_noise_var); dace: none"
                      if noisy else None),
        },
        "indices": entries,
        "headline": head,
        "table": tab,
        "paper": PAPER_STATEMENTS,
        "campaign": {
            "name": cfg.name,
            "design": cfg.design.kind,
            "replicates": cfg.replicates,
            "points": int(len(table)),
            "axes": list(cfg.axes),
            "baseline_run_id": cfg.baseline_run().run_id(engine_version),
            "runs": {  # runs, not points: with replicates each point has several
                "planned": int(len(run_rows)),
                "done": int(run_counts.get("done", 0)),
                "failed": int(run_counts.get("failed", 0)),
                "pending": int(run_counts.get("pending", 0)),
            },
            "ranges": {q: [float(done[q].min()), float(done[q].max())] for q in indices
                       if q in done and done[q].notna().any()},
            # why an index is NaN in the table (in every row, or in the rows named)
            "index_reasons": {q: reasons[q] for q in indices if q in reasons},
        },
        "files": ["summary.json", *files],
    }
    if extra:
        summary.update(extra)
    summary = _clean(summary)
    write_json_atomic(directory / "summary.json", summary)
    return summary


def noise_report(model: Any) -> dict[str, Any] | None:
    """The noise of a fitted surrogate for summary.json: None for an interpolating model, else the estimated
    nugget λ (noise_level) and the mean and largest per-point noise variance (in the index's unit squared).

    Parameters
    ----------
    model : Kriging
        A fitted surrogate.

    Returns
    -------
    dict or None
    """
    nv = np.asarray(getattr(model, "noise_variance_", np.zeros(1)), dtype=float)
    if not np.any(nv > 0):
        return None
    return {"noise_level": float(model.noise_level_), "mean_noise_variance": float(np.mean(nv)),
            "max_noise_variance": float(np.max(nv))}


def _display_order(inputs: tuple[str, ...]) -> list[str]:
    """The paper's x = [L_f, v] order for display (Section 4.2), other inputs after."""
    first = [k for k in ("flat_length_mm", "speed_kmh") if k in inputs]
    return first + [k for k in inputs if k not in first]


def _clean(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, np.generic):
        return _clean(x.item())
    return x


_LABELS = {"speed_kmh": "Vehicle speed v (km/h)", "flat_length_mm": "Wheel flat length $L_f$ (mm)"}


def draw_maps(
    figdir: Path,
    maps: dict[str, tuple[np.ndarray, np.ndarray]],
    axes_values: list[np.ndarray],
    inputs: tuple[str, ...],
    done: pd.DataFrame,
) -> dict[str, str]:
    """Fig. 10 (predicted index) and Fig. 11 (RMSE) of Ye et al. 2021 as 2x2 panels of filled contours (PNG).

    Parameters
    ----------
    figdir : pathlib.Path
        Folder of the figures.
    maps : dict
        Index -> (mean, RMSE) grids.
    axes_values : list of numpy.ndarray
        Grid values per input.
    inputs : tuple of str
        Input names.
    done : pandas.DataFrame
        The runs done (drawn as dots).

    Returns
    -------
    dict
        Figure name -> file.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    # paper's orientation: x = L_f, y = v when both are inputs
    order = (1, 0) if tuple(inputs) == ("speed_kmh", "flat_length_mm") else (0, 1)
    xa, ya = inputs[order[0]], inputs[order[1]]
    xv, yv = axes_values[order[0]], axes_values[order[1]]
    out = {}
    for which, fname, title in ((0, "fig10-indices.png", "Kriging surrogate"), (1, "fig11-rmse.png", "RMSE (Eq. 13)")):
        names = list(maps)
        ncol = 2 if len(names) > 1 else 1
        nrow = int(math.ceil(len(names) / ncol))
        fig, axs = plt.subplots(nrow, ncol, figsize=(5.2 * ncol, 4.2 * nrow), squeeze=False)
        for k, q in enumerate(names):
            ax = axs[k // ncol][k % ncol]
            Z = maps[q][which]
            Z = Z.T if order == (0, 1) else Z  # rows of Z follow inputs[0]; contourf wants rows along y
            cs = ax.contourf(xv, yv, Z, levels=20, cmap="viridis")
            fig.colorbar(cs, ax=ax)
            ax.plot(done[xa], done[ya], "k.", ms=3, clip_on=False)
            ax.set_xlabel(_LABELS.get(xa, xa))
            ax.set_ylabel(_LABELS.get(ya, ya))
            ax.set_title(f"({chr(97 + k)}) {q} {'' if which == 0 else 'RMSE'}".strip())
        for k in range(len(names), nrow * ncol):
            axs[k // ncol][k % ncol].axis("off")
        fig.suptitle(title)
        fig.tight_layout()
        path = figdir / fname
        fig.savefig(path, dpi=110)
        plt.close(fig)
        out["fig10" if which == 0 else "fig11"] = str(path.relative_to(figdir.parent))
    return out


def draw_paper_maps(cfg: CampaignConfig, figdir: Path, models: dict[str, Any], done: pd.DataFrame) -> dict[str, str]:
    """One Fig. 10 and one Fig. 11 PNG per index, drawn by :mod:`trackdamage.plots.maps` (x = L_f, y = v).

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.
    figdir : pathlib.Path
        Folder of the figures.
    models : dict
        Fitted surrogate per index.
    done : pandas.DataFrame
        The runs done (flat length in mm, speed in km/h).

    Returns
    -------
    dict
        Figure name -> file.
    """
    from ..plots.maps import index_map_figure, rmse_map_figure, save_figure

    out = {}
    models = {q: m for q, m in models.items() if not isinstance(m, str)}
    fr = cfg.vary["flat_length_mm"].bounds
    sr = cfg.vary["speed_kmh"].bounds
    n = cfg.surrogate.map_points
    for q, model in models.items():
        if isinstance(model, str):
            continue
        for tag, fn in (("fig10", index_map_figure), ("fig11", rmse_map_figure)):
            label = f"points (means of {cfg.replicates} runs)" if cfg.replicates > 1 else "simulated runs"
            fig = fn(model, done, q, flat_range=fr, speed_range=sr, n=n, sample_label=label)
            path = save_figure(fig, figdir / f"{tag}-{q}.png", dpi=110)  # the file names of `trackdamage paper`
            out[f"{tag}_{q}"] = str(path.relative_to(figdir.parent))
    return out


def report_from_directory(directory: str | Path) -> dict[str, Any]:
    """Rebuild table, indices and report of an existing campaign directory (``trackdamage campaign report``).

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    dict
    """
    from .plan import read_verified_folder
    from .store import RunStore
    from .table import campaign_tables, write_runs, write_table

    cfg, meta, plan = read_verified_folder(directory)
    ev = meta["engine_version"]
    runs, table = campaign_tables(plan, RunStore(directory), cfg)
    table = table_with_indices(table, cfg, ev)
    write_runs(runs, directory)
    write_table(table, directory, axes=cfg.axes, grid=bool(meta.get("grid")))
    extra = None
    ad = Path(directory) / "adaptive.json"
    if ad.is_file():
        from .store import read_json_file

        data, why = read_json_file(ad)
        extra = {"adaptive": data if isinstance(data, dict) else {"error": f"adaptive.json {why or 'is not an object'}"}}
    return make_report(cfg, directory, table, ev, extra=extra, runs=runs)
