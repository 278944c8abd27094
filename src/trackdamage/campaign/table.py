"""The campaign tables: ``runs.csv``, one row per planned run, and ``table.csv``, one row per design point (inputs,
status, summary outputs, indices), as CSV, Parquet, xarray.

With ``replicates = 1`` the two have the same rows and table.csv is exactly the table of a campaign without
replicates. With ``replicates = N > 1`` (runs with seeds base.seed + r) each row of table.csv aggregates the N runs of
its point (:func:`aggregate_replicates`): every numeric summary key ``<key>`` becomes the mean over the replicates,
with ``<key>_sd`` (sample standard deviation, ddof = 1), ``<key>_ci95`` (half-width of the 95 % confidence interval
of the mean, Student t with N - 1 degrees of freedom) and ``n_replicates``; a run summary's own ``<key>_ci95``
(within one run) becomes ``<key>_ci95_within``. The indices are computed from the means (:func:`add_indices`) and get
``q_*_ci95`` by first-order propagation (:func:`add_index_uncertainty`).

Columns of a per-run row: ``run_id, role, status`` then every :class:`~trackdamage.config.RunConfig` field (the inputs; the varied
ones first), then the run summary's scalar keys as the engine returns them (``Q_kN, Q_static_kN, T_s, T_cf,
Tgamma_J_per_m, R_cf, wheel, sim_s, wall_s, ...``; each declared with its unit in
:mod:`trackdamage.postprocess.schema`, which gives the ``units`` attributes of ``table.nc``), then
``R_cf_1e-5_per_axle`` (Table B1's unit) and the indices ``q_TS, q_TCF, q_AW, q_RCF`` (Ye et al. 2021, Eqs. 14, 16,
17, 18) relative to the campaign's baseline run, then ``error``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..config import RunConfig
from .config import INDEX_NAMES
from .design import PlannedRun
from .store import RunStore, StoreError, describe_os_error

FIRST_COLUMNS = ("run_id", "role", "status")
#: two-sided 95 % confidence level of the ``_ci95`` columns
CI_LEVEL = 0.95
#: engine summary key -> Table B1 column name and the factor from the engine's unit to Table B1's unit
R_CF_TABLE_COLUMN = "R_cf_1e-5_per_axle"


def build_table(plan: list[PlannedRun], store: RunStore, axes: tuple[str, ...]) -> pd.DataFrame:
    """One row per planned run, in plan order; runs not yet in the store have status ``pending``.

    Parameters
    ----------
    plan, store
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    axes : tuple of str
        The design axes (columns).

    Returns
    -------
    pandas.DataFrame
    """
    config_fields = list(axes) + [f for f in RunConfig.model_fields if f not in axes]
    if not any(run.config.defects for run in plan):  # a table without defects has no defects column (as before it)
        config_fields.remove("defects")
    for field, default in (("layout", "straight"), ("curve_radius_m", 0.0), ("cant_mm", 0.0), ("transition_m", None),
                           ("curve_direction", "left")):  # likewise the layout and curve fields when all default
        if field not in axes and all(getattr(run.config, field) == default for run in plan):
            config_fields.remove(field)
    rows: list[dict[str, Any]] = []
    summary_keys: list[str] = []
    for run in plan:
        rec = store.read(run.run_id)
        row: dict[str, Any] = {"run_id": run.run_id, "role": run.role, "replicate": run.replicate,
                               "point_id": run.point_id}
        cfg = run.config.model_dump()
        row.update({k: cfg[k] if k in cfg else run.config.value_of(k) for k in config_fields})
        if "defects" in row:  # one text cell (CSV, Parquet): the defect list as canonical JSON
            row["defects"] = json.dumps([d.model_dump() for d in run.config.defects], sort_keys=True)
        if rec is None:
            row["status"] = "pending"
            row["error"] = ""
        else:
            row["status"] = rec.get("status", "failed")
            row["error"] = rec.get("error") or ""
            for k, v in (rec.get("summary") or {}).items():
                if isinstance(v, (list, dict)):
                    continue  # the table holds scalars; full histories stay in the record
                if k in cfg:
                    if v == cfg[k]:
                        continue
                    k = f"summary_{k}"
                if k not in summary_keys:
                    summary_keys.append(k)
                row[k] = v
            row.setdefault("record_wall_s", rec.get("wall_s"))
        rows.append(row)
    cols = list(FIRST_COLUMNS) + ["replicate", "point_id"] + config_fields + summary_keys
    extra = ["record_wall_s", "error"]
    table = pd.DataFrame(rows, columns=cols + extra)
    return table


def campaign_tables(plan: list[PlannedRun], store: RunStore, cfg) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``(runs, table)``: one row per planned run, and one row per design point (see the module docstring).

    Parameters
    ----------
    plan, store, cfg
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.

    Returns
    -------
    tuple of pandas.DataFrame
    """
    runs = build_table(plan, store, cfg.axes)
    if cfg.replicates == 1 and runs["point_id"].equals(runs["run_id"]):
        return runs, runs.drop(columns=["replicate", "point_id"])  # exactly the table of a campaign without replicates
    return runs, aggregate_replicates(runs, cfg)


def t_quantile(n: int) -> float:
    """Two-sided 95 % Student t quantile t_{0.975, n-1} (scipy.stats.t) for a mean of n values; NaN for n < 2.

    Parameters
    ----------
    n : int
        Number of values.

    Returns
    -------
    float
    """
    from scipy.stats import t

    return float(t.ppf(0.5 + CI_LEVEL / 2.0, n - 1)) if n >= 2 else float("nan")


def aggregate_replicates(runs: pd.DataFrame, cfg) -> pd.DataFrame:
    """One row per design point from the per-run table (rows sharing ``point_id``, in plan order).

    For n done replicates with values x_r of a numeric summary key: ``<key>`` = mean x̄, ``<key>_sd`` = s (ddof 1),
    ``<key>_ci95`` = t_{0.975, n-1} s / sqrt(n) (the Student-t confidence interval of a mean of independent
    normal samples; Montgomery & Runger, *Applied Statistics and Probability for Engineers*, Section 8.2); NaN for
    n < 2. A run's own ``<key>_ci95`` (batch means within the run) becomes ``<key>_ci95_within`` =
    sqrt(Σ ci_r²) / n, the half-width of the mean of n independent estimates with those half-widths. Status: done when
    every replicate is done, failed when one failed, else pending; ``n_replicates`` counts the done ones, ``run_ids``
    lists all, ``record_wall_s`` is their total. Config columns come from replicate 0 (its seed is base.seed).

    Parameters
    ----------
    runs : pandas.DataFrame
        The per-run table.
    cfg : CampaignConfig
        The validated campaign configuration.

    Returns
    -------
    pandas.DataFrame
    """
    from ..config import RunConfig

    config_fields = set(RunConfig.model_fields) | set(cfg.axes)  # axes: also the defect keys "defects.<i>.<param>"
    skip = set(FIRST_COLUMNS) | {"replicate", "point_id", "record_wall_s", "error"} | config_fields
    keys = [c for c in runs.columns if c not in skip]
    rows: list[dict[str, Any]] = []
    for pid, grp in runs.groupby("point_id", sort=False):
        first = grp.iloc[0]
        row: dict[str, Any] = {c: first[c] for c in runs.columns if c in config_fields or c in ("role",)}
        row["run_id"] = pid
        st = set(grp["status"])
        row["status"] = "done" if st == {"done"} else ("failed" if "failed" in st else "pending")
        done = grp[grp["status"] == "done"]
        n = len(done)
        row["n_replicates"] = n
        tq = t_quantile(n)
        for k in keys:
            if not (pd.api.types.is_numeric_dtype(runs[k]) and not pd.api.types.is_bool_dtype(runs[k])):
                vals = done[k].dropna()  # text (wheel, model): kept when the replicates agree, else listed
                row[k] = (vals.iloc[0] if (vals == vals.iloc[0]).all() else ";".join(map(str, vals))) if len(vals) \
                    else np.nan
                continue
            if n == 0:
                continue
            x = done[k].to_numpy(dtype=float)
            if k.endswith("_ci95"):
                row[f"{k}_within"] = float(np.sqrt(np.sum(x**2)) / n)
                continue
            # shifted by the first value (Chan, Golub & LeVeque, Amer. Statist. 37 (1983) 242): better conditioned,
            # and identical replicates give exactly their value and sd = 0
            dev = x - x[0]
            row[k] = float(x[0] + np.mean(dev))
            sd = float(np.std(dev, ddof=1)) if n >= 2 else float("nan")
            row[f"{k}_sd"] = sd
            row[f"{k}_ci95"] = tq * sd / math.sqrt(n) if n >= 2 else float("nan")
        row["run_ids"] = ";".join(grp["run_id"])
        row["record_wall_s"] = float(pd.to_numeric(grp["record_wall_s"], errors="coerce").sum())
        errors = [e for e in grp["error"] if isinstance(e, str) and e]
        row["error"] = errors[0] if errors else ""
        rows.append(row)
    out = pd.DataFrame(rows)
    head = ["run_id", "role", "status", "n_replicates"]
    ordered = [c for c in runs.columns if c in out.columns and c not in head and c not in ("record_wall_s", "error")]
    derived = [c for c in out.columns if c not in head and c not in ordered and c not in ("run_ids", "record_wall_s",
                                                                                         "error")]
    # keep each key's _sd, _ci95 next to it
    cols = list(head)
    for c in ordered:
        for d in (c, f"{c}_sd", f"{c}_ci95", f"{c}_ci95_within"):
            if d in out.columns and d not in cols:
                cols.append(d)
    cols += [d for d in derived if d not in cols]
    return out[cols + ["run_ids", "record_wall_s", "error"]]


def write_runs(runs: pd.DataFrame, directory: str | Path) -> Path:
    """Write ``runs.csv`` (one row per planned run) atomically.

    Parameters
    ----------
    runs : pandas.DataFrame
        The per-run table.
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    pathlib.Path
    """
    path = Path(directory) / "runs.csv"
    _atomic_write(path, lambda p: runs.to_csv(p, index=False, float_format="%.10g"))
    return path


def _atomic_write(path: Path, writer) -> None:
    """``writer(tmp)`` to a temporary file in the same directory, then :func:`os.replace` it onto ``path``; a failed
    write (e.g. disk full) removes the temporary file and raises :class:`StoreError` naming ``path``."""
    import os
    import tempfile

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        writer(tmp)
        os.replace(tmp, path)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError) and not isinstance(exc, StoreError):
            raise StoreError(f"cannot write {path}: {describe_os_error(exc)}", exc.errno) from None
        raise


def write_table(table: pd.DataFrame, directory: str | Path, *, axes: tuple[str, ...] | None = None, grid: bool = False) -> list[Path]:
    """Write ``table.csv`` (always), ``table.parquet`` (if pyarrow is installed) and, for a full grid over numeric
    axes, ``table.nc`` (an xarray Dataset over the design axes). Files are written atomically.

    Parameters
    ----------
    table, directory
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    axes : tuple of str, optional
        The design axes.
    grid : bool, optional
        The design is a full grid (also write ``table.nc``).

    Returns
    -------
    list of pathlib.Path
    """
    directory = Path(directory)
    written = []

    def _atomic(path: Path, writer) -> None:
        _atomic_write(path, writer)
        written.append(path)

    _atomic(directory / "table.csv", lambda p: table.to_csv(p, index=False, float_format="%.10g"))
    try:
        import pyarrow  # noqa: F401

        _atomic(directory / "table.parquet", lambda p: _parquet_safe(table).to_parquet(p, index=False))
    except ImportError:
        pass
    if grid and axes:
        ds = table_to_dataset(table, axes)
        if ds is not None:
            for engine in ("h5netcdf", "scipy"):  # h5netcdf needs h5py; scipy writes NetCDF3, always available
                try:
                    _atomic(directory / "table.nc", lambda p: ds.to_netcdf(p, engine=engine))
                    break
                except (ImportError, ValueError):
                    continue
    return written


def read_table(directory: str | Path) -> pd.DataFrame:
    """The campaign table of ``DIR`` (Parquet if present, else CSV).

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    pandas.DataFrame
    """
    from ..errors import InputError

    d = Path(directory)
    if (d / "table.parquet").is_file():
        try:
            return pd.read_parquet(d / "table.parquet")
        except ImportError:
            pass
    if (d / "table.csv").is_file():
        return pd.read_csv(d / "table.csv", keep_default_na=False, na_values=[""])
    raise InputError(f"{d} has no campaign table (table.csv)")


def read_dataset(directory: str | Path):
    """The campaign table of ``DIR`` as an ``xarray.Dataset`` over the design axes (grids only).

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    xarray.Dataset
    """
    from ..errors import InputError
    from .plan import read_plan

    d = Path(directory)
    axes = tuple(read_plan(d)[0].get("axes") or ())
    ds = table_to_dataset(read_table(d), axes)
    if ds is None:
        raise InputError(f"the design of {d} is not a full grid over {', '.join(axes)}: use read_table")
    return ds


def _parquet_safe(table: pd.DataFrame) -> pd.DataFrame:
    out = table.copy()
    for c in out.columns:
        if out[c].dtype == object:
            out[c] = out[c].astype("string")
    return out


def table_to_dataset(table: pd.DataFrame, axes: tuple[str, ...]):
    """The design rows of a grid as an ``xarray.Dataset`` with one dimension per design axis (None if not a grid).

    Numeric outputs become data variables over the axes; ``status`` is kept as a string variable. Units are given as
    ``units`` attributes where the column name carries them.

    Parameters
    ----------
    table : pandas.DataFrame
        The campaign table, one row per design point (summary keys in their schema units).
    axes : tuple of str
        The design axes.

    Returns
    -------
    xarray.Dataset or None
    """
    import xarray as xr

    design = table[table["role"] == "design"]
    if design.empty or any(design.duplicated(list(axes))):
        return None
    idx = pd.MultiIndex.from_frame(design[list(axes)])
    full = pd.MultiIndex.from_product([sorted(set(design[a])) for a in axes], names=list(axes))
    if len(idx) != len(full):
        return None
    keep = [c for c in design.columns if c not in axes and (c == "status" or pd.api.types.is_numeric_dtype(design[c]))]
    frame = design.set_index(list(axes))[keep]
    ds = xr.Dataset.from_dataframe(frame)
    for name in ds.data_vars:
        units = _units_of(str(name))
        if units:
            ds[name].attrs["units"] = units
    for a in axes:
        units = _units_of(a)
        if units:
            ds[a].attrs["units"] = units
    ds.attrs["source"] = "trackdamage campaign table"
    return ds


#: units of the columns that are not summary keys, by the suffix of their name (inputs and derived columns)
_SUFFIX_UNITS = (("_kmh", "km/h"), ("_mm", "mm"), ("_kN", "kN"), ("_m", "m"), ("_ms", "ms"), ("_s", "s"),
                 ("_J_per_m", "J/m"))


def _units_of(name: str) -> str | None:
    """Unit of a table column: a run-summary key (and its ``_sd``, ``_ci95``, ``_ci95_within`` companions) from
    :mod:`trackdamage.postprocess.schema`; Table B1's R_cf column in R_cf's unit; else from the name's suffix."""
    from ..postprocess.schema import column_unit, is_summary_key, unit

    if name == R_CF_TABLE_COLUMN:
        return unit("R_cf")  # the same unit: r_cf_to_table_factor() is 1
    found = column_unit(name)
    if found is not None or is_summary_key(name):
        return found
    for suffix, units in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return units
    return None


# --- indices ------------------------------------------------------------------------------------------------------
def add_indices(table: pd.DataFrame, baseline_run_id: str) -> pd.DataFrame:
    """Add ``q_TS, q_TCF, q_AW, q_RCF`` relative to the baseline run (Ye et al. 2021, Section 4.1).

    The computation is :func:`trackdamage.damage.indices.indices_with_reasons`; this adapter maps the engine's
    summary keys onto Table B1's column names and picks the baseline by run id (so it is unambiguous when several
    runs share speed and flat length, e.g. a varied seed). Rows that are not done get NaN. An index that cannot be
    computed (e.g. q_AW with Tgamma = 0 at the baseline, a perfect track) is NaN, and the reason is in
    ``result.attrs["index_reasons"]`` (``{index: reason}``, also the baseline that is not done): the rest of the
    table is unaffected.

    Parameters
    ----------
    table : pandas.DataFrame
        The campaign table, one row per design point (summary keys in their schema units).
    baseline_run_id : str
        Run id of the baseline run.

    Returns
    -------
    pandas.DataFrame
    """
    from ..damage.indices import indices_with_reasons

    out = table.copy()
    for q in INDEX_NAMES:
        out[q] = np.nan
    reasons: dict[str, str] = {}
    out.attrs["index_reasons"] = reasons
    done = out["status"] == "done"
    if R_CF_TABLE_COLUMN not in out.columns and "R_cf" in out.columns:
        out[R_CF_TABLE_COLUMN] = pd.to_numeric(out["R_cf"], errors="coerce") * r_cf_to_table_factor()
    bl = out[(out["run_id"] == baseline_run_id) & done]
    if not done.any():
        return out
    if bl.empty:
        st = out.loc[out["run_id"] == baseline_run_id, "status"]
        why = f"the baseline run {baseline_run_id} is {st.iloc[0] if len(st) else 'not planned'}, not done"
        reasons.update({q: why for q in INDEX_NAMES if q != "q_RCF"})
    sub = out[done].copy()
    # select the baseline by a marker column so the damage module's row lookup finds exactly that run
    marker = "_is_baseline"
    sub[marker] = (sub["run_id"] == baseline_run_id).astype(int)
    res, why = indices_with_reasons(sub, baseline={marker: 1})
    for q in INDEX_NAMES:
        if q in res.columns:
            out.loc[done, q] = res[q].to_numpy()
        if q in why and q not in reasons:
            reasons[q] = why[q]
    out = add_index_uncertainty(out, baseline_run_id)
    out.attrs["index_reasons"] = reasons
    return out


def _index_inputs(table: pd.DataFrame) -> dict[str, str]:
    """Index -> the table column it is computed from (Eqs. 14, 16, 17, 18)."""
    from ..damage.indices import RCF_COLUMN, TCF_COLUMN, TGAMMA_COLUMN, _q_column

    return {"q_TS": _q_column(table), "q_TCF": TCF_COLUMN, "q_AW": TGAMMA_COLUMN, "q_RCF": RCF_COLUMN}


def _companion(table: pd.DataFrame, col: str, suffix: str) -> np.ndarray | None:
    """``<col><suffix>`` as floats (R_cf in Table B1's unit falls back to the engine's ``R_cf<suffix>``)."""
    if col + suffix in table.columns:
        return pd.to_numeric(table[col + suffix], errors="coerce").to_numpy(dtype=float)
    if col == R_CF_TABLE_COLUMN and "R_cf" + suffix in table.columns:
        return pd.to_numeric(table["R_cf" + suffix], errors="coerce").to_numpy(dtype=float) * r_cf_to_table_factor()
    return None


def index_derivatives(q: str, x: np.ndarray, x0: float) -> tuple[np.ndarray, np.ndarray]:
    """∂q/∂x and ∂q/∂x0 of an index q(x, x0) at the point's mean x and the baseline's mean x0:
    q_TS = (x/x0)^1.21 (Eq. 14): 1.21 (x/x0)^0.21 / x0 and −1.21 q / x0; q_TCF, q_AW = x/x0 (Eqs. 16, 17): 1/x0 and
    −x/x0²; q_RCF = x (Eq. 18): 1 and 0.

    Parameters
    ----------
    q : str
        Index name (``"q_TS"``, ``"q_TCF"``, ``"q_AW"``, ``"q_RCF"``).
    x : numpy.ndarray
        Mean of the index's input at the points (its summary unit).
    x0 : float
        Mean at the baseline (same unit).

    Returns
    -------
    tuple of numpy.ndarray
        ∂q/∂x and ∂q/∂x0 (per unit of x).
    """
    from ..damage.settlement import SETTLEMENT_EXPONENT as a

    x = np.asarray(x, dtype=float)
    if q == "q_TS":
        return a * (x / x0) ** (a - 1.0) / x0, -a * (x / x0) ** a / x0
    if q in ("q_TCF", "q_AW"):
        return np.full_like(x, 1.0 / x0), -x / x0**2
    return np.ones_like(x), np.zeros_like(x)


def add_index_uncertainty(table: pd.DataFrame, baseline_run_id: str) -> pd.DataFrame:
    """``q_*_ci95`` and ``q_*_noise_var`` for each index whose input has ``_ci95`` (resp. ``_sd``) columns.

    First-order (delta-method) propagation of the two independent means x (the point) and x0 (the baseline)
    (JCGM 100:2008, GUM, Eq. 10): ci95(q) = sqrt((∂q/∂x · ci95(x))² + (∂q/∂x0 · ci95(x0))²), derivatives from
    :func:`index_derivatives`. For the baseline row itself x = x0 is one mean, so the total derivative
    ∂q/∂x + ∂q/∂x0 applies (0 for the ratios: q = 1 exactly).

    ``q_*_noise_var`` = (∂q/∂x)² s²/n, the variance of q from the point's OWN replicate mean only (s = ``<x>_sd``,
    n = ``n_replicates``): the noise variance the campaign's surrogates are fitted with. The baseline's error is left
    out there: it is common to every point (it scales the whole surface), not independent noise.

    Parameters
    ----------
    table, baseline_run_id : pandas.DataFrame, str
        As in :func:`add_indices`.

    Returns
    -------
    pandas.DataFrame
    """
    out = table.copy()
    bl = out.index[out["run_id"] == baseline_run_id]
    if len(bl) != 1:
        return out
    b = out.index.get_loc(bl[0])
    is_bl = (out["run_id"] == baseline_run_id).to_numpy()
    n_rep = pd.to_numeric(out["n_replicates"], errors="coerce").to_numpy(float) if "n_replicates" in out else None
    for q, col in _index_inputs(out).items():
        if q not in out.columns or col not in out.columns:
            continue
        x = pd.to_numeric(out[col], errors="coerce").to_numpy(dtype=float)
        x0 = x[b]
        if q != "q_RCF" and not (np.isfinite(x0) and x0 > 0):
            continue
        dx, dx0 = index_derivatives(q, x, x0)
        dx_own = np.where(is_bl, dx + dx0, dx)
        ci = _companion(out, col, "_ci95")
        if ci is not None:
            val = np.sqrt((dx * ci) ** 2 + (dx0 * ci[b]) ** 2)
            out[f"{q}_ci95"] = np.where(is_bl, np.abs(dx_own * ci), val)
        sd = _companion(out, col, "_sd")
        if sd is not None and n_rep is not None:
            out[f"{q}_noise_var"] = dx_own**2 * sd**2 / n_rep
    return out


def r_cf_to_table_factor() -> float:
    """Factor from the engine's ``R_cf`` to Table B1's unit (1e-5 per axle): 1, the engine reports R_cf in 1e-5 per
    axle passage (:mod:`trackdamage.postprocess.schema`)."""
    return 1.0


def is_finite_number(x: Any) -> bool:
    """Whether ``x`` converts to a finite float.

    Parameters
    ----------
    x : object
        Any value.

    Returns
    -------
    bool
    """
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False
