"""A campaign folder's identity and plan: ``campaign.json`` and ``plan.json``, written and verified.

The lower half of :mod:`trackdamage.campaign.runner` (which runs campaigns): what the report, the tables, the
adaptive design and the status need to read a folder, without importing the runner (no import cycles, issue 11).
File layout and resume rules: :mod:`trackdamage.campaign.runner`.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any, Callable

from ..errors import InputError
from .config import CampaignConfig
from .design import PlannedRun
from .store import check_fields, config_hash_error, read_json_file, write_json_atomic

PLAN_SCHEMA = 1


def campaign_identity(cfg: CampaignConfig) -> str:
    """The hash that says which campaign a folder belongs to: SHA-256 of the validated config (canonical JSON, sorted
    keys) without ``replicates`` (see the module docstring).

    Parameters
    ----------
    cfg : CampaignConfig
        The validated campaign configuration.

    Returns
    -------
    str
    """
    return hashlib.sha256(json.dumps(_identity_dict(cfg), sort_keys=True).encode()).hexdigest()[:16]


def _identity_dict(cfg: CampaignConfig) -> dict[str, Any]:
    data = cfg.model_dump(mode="json")
    data.pop("replicates", None)
    return _numbers_as_floats(data)


def _numbers_as_floats(x: Any) -> Any:
    """Integers as floats (``[30, 60]`` in a TOML and ``--speeds 30,60`` are the same levels, the same runs)."""
    if isinstance(x, dict):
        return {k: _numbers_as_floats(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_numbers_as_floats(v) for v in x]
    if isinstance(x, int) and not isinstance(x, bool):
        return float(x)
    return x


def _differences(a: Any, b: Any, prefix: str = "") -> list[str]:
    """Dotted keys where two JSON values differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            out += _differences(a.get(k), b.get(k), f"{prefix}{k}.")
        return out
    return [] if a == b else [prefix.rstrip(".") or "(config)"]


def write_plan(directory: Path, cfg: CampaignConfig, plan: list[PlannedRun], engine_version: str) -> None:
    """Write ``campaign.json`` and ``plan.json`` into ``directory`` atomically.

    Parameters
    ----------
    directory, cfg, plan, engine_version
        Shared campaign parameters, described once in :mod:`trackdamage.campaign`.
    """
    ident = campaign_identity(cfg)
    write_json_atomic(
        directory / "campaign.json",
        {"schema": PLAN_SCHEMA, "engine_version": engine_version, "campaign_hash": ident,
         "config": cfg.model_dump(mode="json")},
    )
    write_json_atomic(
        directory / "plan.json",
        {
            "schema": PLAN_SCHEMA,
            "engine_version": engine_version,
            "campaign_hash": ident,
            "axes": list(cfg.axes),
            "grid": cfg.design.kind == "grid",
            "replicates": cfg.replicates,
            "baseline_run_id": next(r.run_id for r in plan if r.run_id == cfg.baseline_run().run_id(engine_version)),
            "runs": [{"run_id": r.run_id, "point": r.point, "role": r.role, "replicate": r.replicate,
                      "point_id": r.point_id, "config": r.config.model_dump()} for r in plan],
        },
    )


PLAN_FIELDS = {"schema": (int,), "engine_version": (str,), "runs": (list,)}
PLAN_OPTIONAL = {"axes": (list,), "grid": (bool,), "replicates": (int,), "baseline_run_id": (str,),
                 "campaign_hash": (str,)}
PLAN_RUN_FIELDS = {"run_id": (str,), "point": (dict,), "role": (str,), "config": (dict,)}
PLAN_RUN_OPTIONAL = {"replicate": (int,), "point_id": (str,)}
CAMPAIGN_FIELDS = {"schema": (int,), "engine_version": (str,), "config": (dict,)}
CAMPAIGN_OPTIONAL = {"campaign_hash": (str,)}


def _check_head(data: Any, fields: dict, optional: dict) -> str | None:
    """Why a plan.json or campaign.json content is not valid at its top level (fields, types, schema), or None."""
    why = check_fields(data, fields, optional)
    if why is None and data["schema"] != PLAN_SCHEMA:
        why = f"schema {data['schema']!r} is not {PLAN_SCHEMA}"
    return why


def check_plan(data: Any) -> tuple[list[PlannedRun] | None, str | None]:
    """``(runs, None)`` for a valid plan.json content, else ``(None, why)``: fields and types, schema, and every
    run's config (validated as a RunConfig) hashing with the plan's engine version to its run id.

    Parameters
    ----------
    data : object
        Parsed content of plan.json.

    Returns
    -------
    tuple
    """
    from ..config import RunConfig

    why = _check_head(data, PLAN_FIELDS, PLAN_OPTIONAL)
    if why is not None:
        return None, why
    ev = data["engine_version"]
    runs = []
    for i, r in enumerate(data["runs"]):
        why = check_fields(r, PLAN_RUN_FIELDS, PLAN_RUN_OPTIONAL)
        if why is None and r["role"] not in ("design", "baseline"):
            why = f"role {r['role']!r} is not design or baseline"
        if why is None:
            why = config_hash_error(r["config"], ev, r["run_id"])
        if why is not None:
            return None, f"runs[{i}] {why}"
        runs.append(PlannedRun(point=r["point"], config=RunConfig.from_dict(r["config"]), run_id=r["run_id"],
                               role=r["role"], replicate=int(r.get("replicate", 0)),
                               point_id=r.get("point_id") or r["run_id"]))
    if not runs:
        return None, "has no runs"
    bid = data.get("baseline_run_id")
    if bid is not None and bid not in {r.run_id for r in runs}:
        return None, f"its baseline_run_id {bid} is not one of its runs"
    return runs, None


def check_campaign(data: Any) -> tuple[CampaignConfig | None, str | None]:
    """``(config, None)`` for a valid campaign.json content, else ``(None, why)``.

    Parameters
    ----------
    data : object
        Parsed content of campaign.json.

    Returns
    -------
    tuple
    """
    why = _check_head(data, CAMPAIGN_FIELDS, CAMPAIGN_OPTIONAL)
    if why is not None:
        return None, why
    try:
        return CampaignConfig.from_dict(data["config"]), None
    except (InputError, ValueError, TypeError) as exc:
        return None, f"its config is not a valid campaign: {exc}"


def _load_checked(path: Path, check: Callable) -> tuple[Any, Any, str | None]:
    """``(content, check(content)[0], None)`` for a file that parses and passes ``check``, else ``(.., .., why)``."""
    data, why = read_json_file(path)
    if why is not None:
        return None, None, why
    checked, why = check(data)
    return data, checked, why


def _recover_hint(directory: Path) -> str:
    return (f"run the campaign's TOML again into it (`trackdamage campaign run CAMPAIGN.toml --out {directory}`): it "
            "rebuilds the file, keeps the bad one under quarantine/ and reuses every stored run")


def read_plan(directory: str | Path) -> tuple[dict[str, Any], list[PlannedRun]]:
    """Read and verify ``DIR/plan.json`` (for status and report); :class:`InputError` if it is missing or bad.

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    tuple
    """
    d = Path(directory)
    p = d / "plan.json"
    if not p.is_file():
        raise InputError(f"{directory} is not a campaign directory (no plan.json)")
    data, runs, why = _load_checked(p, check_plan)  # plan.json files from before replicates: no replicate, point_id
    if why is not None:
        raise InputError(f"{p}: {why}; {_recover_hint(d)}")
    return data, runs


def read_campaign(directory: str | Path) -> tuple[dict[str, Any], CampaignConfig]:
    """Read and verify ``DIR/campaign.json``; :class:`InputError` if it is missing or bad.

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    tuple
    """
    d = Path(directory)
    p = d / "campaign.json"
    if not p.is_file():
        raise InputError(f"{directory} is not a campaign directory (no campaign.json)")
    data, cfg, why = _load_checked(p, check_campaign)
    if why is not None:
        raise InputError(f"{p}: {why}; {_recover_hint(d)}")
    return data, cfg


def read_campaign_config(directory: str | Path) -> CampaignConfig:
    """The verified campaign configuration of a folder (:func:`read_campaign`).

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    CampaignConfig
    """
    return read_campaign(directory)[1]


def read_verified_folder(directory: str | Path) -> tuple[CampaignConfig, dict[str, Any], list[PlannedRun]]:
    """campaign.json and plan.json of a folder, each verified, and consistent (same engine version).

    Parameters
    ----------
    directory : str or pathlib.Path
        The campaign folder.

    Returns
    -------
    tuple
    """
    meta_c, cfg = read_campaign(directory)
    meta, plan = read_plan(directory)
    if meta_c["engine_version"] != meta["engine_version"]:
        raise InputError(
            f"{Path(directory) / 'plan.json'} is for engine {meta['engine_version']!r} but campaign.json for "
            f"{meta_c['engine_version']!r}; {_recover_hint(Path(directory))}"
        )
    return cfg, meta, plan
