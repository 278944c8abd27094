"""The four relative quantification indices of the paper, per run and for a whole campaign table.

Reference: Ye, Shi, Poveda-Reyes & Hecht, J. Zhejiang Univ. Sci. A, Sec. 4.1:

* ``q_TS  = T_sf / T_so = (Q_sf / Q_so)**1.21``  (Eq. (14); the constants of Eq. (3) cancel),
* ``q_TCF = T_cff / T_cfo``                       (Eq. (16)),
* ``q_AW  = Tgamma_f / Tgamma_o``                 (Eq. (17)),
* ``q_RCF = R_cf``                                (Eq. (18); in the paper's unit 1e-5 per axle, no baseline because
  the healthy vehicle gives R_cf = 0).

The subscript ``o`` is the baseline run: the healthy vehicle (flat length 0 mm) at 30 km/h in the paper.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..errors import InputError
from ..validation import finite, positive
from ._checks import non_negative_array, positive_array, scalar_or_array
from .settlement import SETTLEMENT_EXPONENT

#: The paper's baseline run: normal (healthy) vehicle at 30 km/h (Sec. 4.1).
PAPER_BASELINE = {"speed_kmh": 30, "flat_length_mm": 0}

#: Names of the index columns, in the paper's order.
INDEX_NAMES = ("q_TS", "q_TCF", "q_AW", "q_RCF")

#: Column needed for each index. Q may come in kN (Table B1) or in N; the ratio is unit-free.
Q_COLUMNS = ("Q_kN", "Q_N")
TCF_COLUMN = "T_cf"
TGAMMA_COLUMN = "Tgamma_J_per_m"
RCF_COLUMN = "R_cf_1e-5_per_axle"


def q_ts(Q, Q0):
    """Track settlement index ``(Q / Q0)**1.21`` (paper Eq. (14)); Q and Q0 in the same unit, Q0 > 0.

    Parameters
    ----------
    Q : float or array_like
        Wheel force driving settlement (any force unit, e.g. N).
    Q0 : float
        Baseline force, same unit as ``Q``, > 0.

    Returns
    -------
    float or numpy.ndarray
        q_TS [1].
    """
    q = non_negative_array("Q", Q)
    q0 = positive("Q0 (baseline Q)", Q0)
    return scalar_or_array((q / q0) ** SETTLEMENT_EXPONENT)


def q_tcf(T_cf, T_cf0):
    """Track component fatigue index ``T_cf / T_cf0`` (paper Eq. (16)); T_cf0 > 0.

    Parameters
    ----------
    T_cf : float or array_like
        Track component fatigue sum of Eq. (4) [N³].
    T_cf0 : float
        Baseline value, same unit, > 0.

    Returns
    -------
    float or numpy.ndarray
        q_TCF [1].
    """
    t = non_negative_array("T_cf", T_cf)
    t0 = positive("T_cf0 (baseline T_cf)", T_cf0)
    return scalar_or_array(t / t0)


def q_aw(Tgamma, Tgamma0):
    """Abrasive wear index ``Tgamma / Tgamma0`` (paper Eq. (17)); Tgamma0 > 0.

    Parameters
    ----------
    Tgamma : float or array_like
        Wear number Tγ [N].
    Tgamma0 : float
        Baseline wear number [N], > 0.

    Returns
    -------
    float or numpy.ndarray
        q_AW [1].
    """
    t = non_negative_array("Tgamma", Tgamma)
    t0 = positive("Tgamma0 (baseline Tgamma)", Tgamma0)
    return scalar_or_array(t / t0)


def q_rcf(R_cf):
    """RCF index ``q_RCF = R_cf`` (paper Eq. (18)), in the paper's unit of 1e-5 per axle (pass R_cf in that unit).

    Parameters
    ----------
    R_cf : float or array_like
        RCF damage per axle, in units of 1e-5 per axle.

    Returns
    -------
    float or numpy.ndarray
        q_RCF, in units of 1e-5 per axle.
    """
    return scalar_or_array(non_negative_array("R_cf (1e-5/axle)", R_cf))


def _q_column(table: pd.DataFrame) -> str:
    for name in Q_COLUMNS:
        if name in table.columns:
            return name
    return Q_COLUMNS[0]


def baseline_row(table: pd.DataFrame, baseline: Mapping[str, float] | None = None) -> pd.Series:
    """The single row of ``table`` matching every ``column: value`` of ``baseline`` (default: the paper's).

    Raises InputError when a baseline column is missing, no row matches, or more than one row matches.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per run.
    baseline : Mapping of str to float, optional
        Column values identifying the baseline row, in the table's units (default: the paper's).

    Returns
    -------
    pandas.Series
    """
    if baseline is None:
        baseline = PAPER_BASELINE
    if not isinstance(baseline, Mapping) or not baseline:
        raise InputError(f"baseline must be a non-empty mapping of column to value, got {baseline!r}")
    missing = [c for c in baseline if c not in table.columns]
    if missing:
        raise InputError(f"baseline column(s) not in the table: {', '.join(map(str, missing))}")
    mask = np.ones(len(table), dtype=bool)
    for col, value in baseline.items():
        v = finite(f"baseline {col}", value)
        mask &= np.isclose(table[col].to_numpy(dtype=float), v, rtol=1e-9, atol=1e-9)
    n = int(mask.sum())
    desc = ", ".join(f"{k}={v}" for k, v in baseline.items())
    if n == 0:
        raise InputError(f"baseline run ({desc}) is not in the table")
    if n > 1:
        raise InputError(f"baseline ({desc}) is ambiguous: it matches {n} rows")
    return table.loc[mask].iloc[0]


def quantification_indices(table: pd.DataFrame, baseline: Mapping[str, float] | None = None) -> pd.DataFrame:
    """Return a copy of ``table`` with the columns q_TS, q_TCF, q_AW, q_RCF added (paper Eqs. (14), (16)-(18)).

    Parameters
    ----------
    table : DataFrame
        One row per run, with columns ``Q_kN`` (or ``Q_N``), ``T_cf``, ``Tgamma_J_per_m``, ``R_cf_1e-5_per_axle``
        and the baseline's key columns (Table B1 of the paper has all of them).
    baseline : mapping, optional
        Column values that select the baseline run; default ``{"speed_kmh": 30, "flat_length_mm": 0}`` (the paper's).

    Raises
    ------
    InputError
        Missing columns (named), baseline not in the table or ambiguous, NaN or negative values, a zero baseline.
    """
    if not isinstance(table, pd.DataFrame):
        raise InputError(f"table must be a pandas DataFrame, got {type(table).__name__}")
    q_col = _q_column(table)
    required = [q_col, TCF_COLUMN, TGAMMA_COLUMN, RCF_COLUMN]
    missing = [c for c in required if c not in table.columns]
    if missing:
        hint = " (or Q_N)" if q_col in missing else ""
        raise InputError(f"table lacks column(s): {', '.join(missing)}{hint}")
    for col in required:
        values = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            i = int(np.argmax(bad))
            raise InputError(f"column {col} has a missing or non-numeric value in row {table.index[i]!r}")
        if (values < 0).any():
            i = int(np.argmax(values < 0))
            raise InputError(f"column {col} has a negative value {values[i]!r} in row {table.index[i]!r}")
    base = baseline_row(table, baseline)
    out = table.copy()
    out["q_TS"] = q_ts(table[q_col].to_numpy(dtype=float), base[q_col])
    out["q_TCF"] = q_tcf(table[TCF_COLUMN].to_numpy(dtype=float), base[TCF_COLUMN])
    out["q_AW"] = q_aw(table[TGAMMA_COLUMN].to_numpy(dtype=float), base[TGAMMA_COLUMN])
    out["q_RCF"] = q_rcf(table[RCF_COLUMN].to_numpy(dtype=float))
    return out


#: index -> (equation of Ye et al. 2021, whether it is relative to the baseline)
_INDEX_EQUATIONS = {"q_TS": ("Eq. (14)", True), "q_TCF": ("Eq. (16)", True), "q_AW": ("Eq. (17)", True),
                    "q_RCF": ("Eq. (18)", False)}


def indices_with_reasons(
    table: pd.DataFrame, baseline: Mapping[str, float] | None = None
) -> tuple[pd.DataFrame, dict[str, str]]:
    """The indices of :func:`quantification_indices`, but what cannot be computed is NaN with the reason.

    Returns ``(table with q_TS, q_TCF, q_AW, q_RCF, {index: reason})``. An index is NaN in every row, with its
    reason, when its input column is missing, the baseline row is missing or ambiguous, or (q_TS, q_TCF, q_AW,
    Eqs. (14), (16), (17) of Ye et al. 2021 divide by the baseline's value) the baseline's value is not a number
    > 0, e.g. Tgamma0 = 0 on a perfect track. A row whose input is missing, not a number or negative gets NaN for
    that index only, and the reason counts those rows. The formulas are those of :func:`q_ts` ... :func:`q_rcf`.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per run with the input columns of the indices (units of :func:`quantification_indices`).
    baseline : Mapping of str to float, optional
        Column values identifying the baseline row (default: the paper's baseline run).

    Returns
    -------
    tuple
        The table with the index columns [1], and a dict index -> reason.
    """
    if not isinstance(table, pd.DataFrame):
        raise InputError(f"table must be a pandas DataFrame, got {type(table).__name__}")
    out = table.copy()
    reasons: dict[str, str] = {}
    q_col = _q_column(table)
    columns = {"q_TS": q_col, "q_TCF": TCF_COLUMN, "q_AW": TGAMMA_COLUMN, "q_RCF": RCF_COLUMN}
    try:
        base = baseline_row(table, baseline)
        base_error = None
    except InputError as exc:
        base, base_error = None, str(exc)
    for q, col in columns.items():
        out[q] = np.nan
        eq, relative = _INDEX_EQUATIONS[q]
        if col not in table.columns:
            reasons[q] = f"the table has no {col} column"
            continue
        x = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
        ok = np.isfinite(x) & (x >= 0)
        if relative:
            if base is None:
                reasons[q] = f"{base_error} ({q}, {eq}, is relative to the baseline run)"
                continue
            x0 = pd.to_numeric(pd.Series([base[col]]), errors="coerce").to_numpy(dtype=float)[0]
            if not (np.isfinite(x0) and x0 > 0):
                reasons[q] = (f"the baseline run's {col} is {x0:g}; {q} = value / baseline value ({eq}) needs it > 0"
                              + (" (no wear at the baseline: a perfect track, irregularity = 'none'?)"
                                 if col == TGAMMA_COLUMN else ""))
                continue
        vals = np.full(len(x), np.nan)
        if ok.any():
            if q == "q_TS":
                vals[ok] = q_ts(x[ok], x0)
            elif q == "q_TCF":
                vals[ok] = q_tcf(x[ok], x0)
            elif q == "q_AW":
                vals[ok] = q_aw(x[ok], x0)
            else:
                vals[ok] = q_rcf(x[ok])
        out[q] = vals
        if not ok.all():
            n_bad = int((~ok).sum())
            reasons[q] = f"{n_bad} of {len(x)} row(s) have a missing, non-numeric or negative {col}: NaN there"
    return out, reasons


__all__ = [
    "INDEX_NAMES",
    "indices_with_reasons",
    "PAPER_BASELINE",
    "baseline_row",
    "q_aw",
    "q_rcf",
    "q_tcf",
    "q_ts",
    "quantification_indices",
]
