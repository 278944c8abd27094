"""A stand-in simulator: the paper's own results (Table B1) looked up by speed and flat length.

Used to benchmark the sampling strategy (adaptive vs full grid) against the paper's response surface and to test the
campaign machinery without the cost of the engine. It answers only at the 63 points of the paper's grid; any other
point, or any other wheel than 1R, is an :class:`~trackdamage.errors.InputError` (so it also exercises the failed-run
path). Outputs use the engine's summary keys, with R_cf both in the engine's convention and in Table B1's unit.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from ..errors import InputError

#: Keys the run store apart from the engine's runs.
ORACLE_VERSION = "paper-table-b1"


@lru_cache(maxsize=1)
def _table() -> dict[tuple[float, float], dict[str, float]]:
    from ..data import load_table_b1

    t = load_table_b1()
    return {
        (float(r["speed_kmh"]), float(r["flat_length_mm"])): {k: float(v) for k, v in r.items()}
        for _, r in t.iterrows()
    }


def paper_table_run(config: dict[str, Any]) -> dict[str, Any]:
    """Summary of the run at ``config['speed_kmh']``, ``config['flat_length_mm']`` from Table B1 of Ye et al.

    Parameters
    ----------
    config : dict
        A run configuration with ``speed_kmh`` [km/h] and ``flat_length_mm`` [mm].

    Returns
    -------
    dict
        The summary (schema units).
    """
    key = (float(config.get("speed_kmh", 30.0)), float(config.get("flat_length_mm", 0.0)))
    row = _table().get(key)
    if row is None:
        raise InputError(
            f"Table B1 has no run at speed_kmh={key[0]:g}, flat_length_mm={key[1]:g} "
            "(it holds 30..90 km/h by 10 and 0..40 mm by 5)"
        )
    if str(config.get("wheel", "1R")).upper() != "1R":
        raise InputError(f"Table B1 has the flat on wheel 1R only, got wheel={config.get('wheel')!r}")
    if config.get("defects"):
        raise InputError(f"Table B1 has no wheel defects besides the flat, got defects={list(config['defects'])!r}")
    return {
        "Q_kN": row["Q_kN"],
        "T_s": row["T_s"],
        "T_cf": row["T_cf"],
        "Tgamma_J_per_m": row["Tgamma_J_per_m"],
        "R_cf_1e-5_per_axle": row["R_cf_1e-5_per_axle"],
        "wheel": "1R",
    }
